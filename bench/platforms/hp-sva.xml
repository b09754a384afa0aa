<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- A cluster like the HP Scalable Visualization Array of the seed (Kumar & Lupton, EGPGV 2009),
     as far as HP's description allows (issue 20). One rank a render node, the nodes on one
     InfiniBand switch (a crossbar: a private link a node, no backbone limit), up to 128 nodes.
     Sources, each parameter:
     - nodes: HP xw8200 / xw9300 workstations (Intel EM64T or AMD Opteron) with NVIDIA Quadro FX
       3450 / 4500, system interconnect InfiniBand, GigE or Myrinet, one to three racks in the
       bounded configuration ("HP Scalable Visualization Array (SVA) Software" user manual, ch. 3).
     - bw 1GBps: InfiniBand 4x SDR, the InfiniBand of those years: 10 Gb/s signalling, 8 Gb/s of
       data a direction after 8b/10b coding (the InfiniBand specification's SDR rate).
     - lat 2us a link (4 us for the two links of a route): the small-message MPI latency of 4.1 us
       that Liu et al. measured on InfiniBand with PCI Express ("Evaluating InfiniBand performance
       with PCI Express", IEEE Micro 2005).
     - speed 0.3Gf against smpi/host-speed 1Gf: a 2005 Opteron or Xeon core composites at about
       0.3 of this machine's core (6.4 GB/s of DDR-400 against about 20 GB/s here; an estimate).
     - network/crosstraffic 0: no reverse stream of acknowledgements (InfiniBand acknowledges in
       its adapters; as bench/platforms/fat-tree-edr.xml). With SMPI's default 5 % a flow's rate
       was 1 / 1.05 GB/s, and the model read -4 % to -6 % at every count (2026-12-22).
     The model's alpha and beta: the zone's props. -->
<platform version="4.1">
  <config>
    <prop id="smpi/bw-factor" value="0:1"/>
    <prop id="smpi/lat-factor" value="0:1"/>
    <prop id="network/crosstraffic" value="0"/>
  </config>
  <zone id="hp-sva" routing="Full">
    <prop id="model.latency" value="4e-6"/>
    <prop id="model.bandwidth" value="1e9"/>
    <cluster id="sva" prefix="rank-" suffix="" radical="0-127" speed="0.3Gf" bw="1GBps" lat="2us"
             sharing_policy="SPLITDUPLEX"/>
  </zone>
</platform>
