<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- A Blue Gene/P-like machine (issue 20), to set beside the published radix-k figures (Kendall et
     al., EGPGV 2010, on the Blue Gene/P Intrepid). Four ranks a node (virtual-node mode: a rank a
     core), nodes on a 3D torus; scripts/simulate writes the torus for the job: @HOSTS@ nodes
     = ranks / 4, dimensions @TORUS@ as a partition of that size is shaped (8x8x8 = 512 nodes,
     8x8x16 a rack, racks joined along the longer axes).
     Sources, each parameter:
     - bw 425MBps a torus link and direction, lat 0.1us a hop: the Blue Gene/P torus as IBM
       describes it ("Overview of the IBM Blue Gene/P project", IBM J. Res. & Dev. 52(1/2), 2008:
       six links a node at 425 MB/s each way, about 100 ns a hop), recalled here, not re-read in
       this session.
     - 4 cores of 850 MHz a node (KAUST's Shaheen description of its Blue Gene/P racks: "1024
       quad-core, 32-bit, 850 MHz PowerPC compute nodes" a rack). speed 0.25Gf against
       smpi/host-speed 1Gf: a rank composites at a quarter of this machine's core, the ratio of the
       node's 13.6 GB/s memory bandwidth shared by four cores (3.4 GB/s a core, same source as the
       links) to the roughly 13 GB/s one core here reaches (an estimate; docs/scale.md).
     - loopback 3.4GBps, 0.5us: ranks on one node exchange through memory, at one core's share of
       the node's memory bandwidth (an assumption: BG/P's intra-node MPI was not measured).
     - MPI latency is not added on top of the hops: SMPI's latency factor is 1 and the per-message
       software cost of BG/P's MPI (a few microseconds) is not modelled, so small messages are
       optimistic here. -->
<platform version="4.1">
  <config>
    <prop id="smpi/bw-factor" value="0:1"/>
    <prop id="smpi/lat-factor" value="0:1"/>
  </config>
  <zone id="bgp-torus" routing="Full">
    <prop id="model.latency" value="2e-6"/>
    <prop id="model.bandwidth" value="425e6"/>
    <cluster id="bgp" prefix="rank-" suffix="" radical="0-@LAST@" speed="0.25Gf" core="4"
             bw="425MBps" lat="0.1us" sharing_policy="SPLITDUPLEX" topology="TORUS" topo_parameters="@TORUS@"
             loopback_bw="3.4GBps" loopback_lat="0.5us"/>
  </zone>
</platform>
