<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- A GPU cluster on EDR InfiniBand (issue 20): one rank a node, a three-level fat tree of 36-port
     switches with full bisection (18 ports down and 18 up at the two lower levels), 18·18·16 = 5184
     nodes; a job of N ranks takes hosts 0..N-1, which fills leaf switches in order, as a batch
     scheduler packing a job does.
     Sources, each parameter:
     - bw 12.5 GBps: EDR's 100 Gb/s a port and direction (Olusanya & Hussain, "Need for speed:
       comparing FDR and EDR InfiniBand", Dell HPC blog, 2016-02-02: "theoretical uni-directional
       bandwidth for EDR is 100 Gb/s"), with SMPI's bandwidth factor set to 1: no MPI efficiency
       loss is modelled, so simulated times are a lower bound on that count.
     - lat 0.3 us a link: three to five links on a route give an MPI latency of about 1-1.5 us,
       what EDR adapters are usually quoted at; an assumption, not a measurement.
     - speed 1Gf with smpi/host-speed 1Gf: a node composites at this machine's speed (a modern
       server core and the dev VM's EPYC core are taken as equal; an assumption).
     - network/crosstraffic 0: SMPI's network model by default also loads each flow's reverse
       route at 5 % of its rate (TCP's acknowledgements); InfiniBand's reliable connections
       acknowledge in the adapters, packets of a few bytes (the InfiniBand specification's ACK
       packets), so that stream is left out. With it on, direct send at 36 ranks (4 Mpx dense)
       read 7.30 ms, without it 5.65 against a model of 5.50: more than 5 % of the rate would
       take (docs/scale.md, Session 24).
     The cost model's alpha and beta for this platform are the zone's props below (scripts/simulate
     passes them to composite_scale, which measures gamma): alpha a route's latency, up to six
     links, beta the link rate, and the tree's shape (model.fat_tree: the cluster's down ports a
     level) for direct send's exchange on its links (compositor/fat_tree.hpp). -->
<platform version="4.1">
  <config>
    <prop id="smpi/bw-factor" value="0:1"/>
    <prop id="smpi/lat-factor" value="0:1"/>
    <prop id="network/crosstraffic" value="0"/>
  </config>
  <zone id="fat-tree-edr" routing="Full">
    <prop id="model.latency" value="1.8e-6"/>
    <prop id="model.bandwidth" value="12.5e9"/>
    <prop id="model.fat_tree" value="18,18,16"/>
    <cluster id="edr" prefix="rank-" suffix="" radical="0-5183" speed="1Gf" bw="12.5GBps" lat="0.3us"
             sharing_policy="SPLITDUPLEX" topology="FAT_TREE" topo_parameters="3;18,18,16;1,18,18;1,1,1"/>
  </zone>
</platform>
