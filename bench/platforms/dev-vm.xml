<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- The project's development machine as SMPI sees it (issue 20): ranks that exchange through
     Open MPI's shared-memory transport, modelled as a cluster of hosts, one a rank.
     speed: equal to scripts/simulate's smpi/host-speed, so that a simulated rank's computation
     takes the time measured for it on this machine.
     NOT CALIBRATED YET: bw is composite_bench's measured point-to-point rate between two real
     ranks here (about 5.5 GB/s one way), lat a guess for shared-memory MPI; the backbone twice
     that. Under SMPI's default network model the benchmark measures 10-13 GB/s point to point on
     this platform, so the model's bandwidth factors still have to be understood and fitted
     before any simulated time is compared with a real run. -->
<platform version="4.1">
  <zone id="dev-vm" routing="Full">
    <cluster id="dev-vm-cluster" prefix="rank-" suffix="" radical="0-4095" speed="1Gf"
             bw="5.5GBps" lat="1us" sharing_policy="SPLITDUPLEX" bb_bw="11GBps" bb_lat="0us"/>
  </zone>
</platform>
