<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- The project's development machine as SMPI sees it (issue 20), calibrated against real runs here
     (docs/scale.md, calibration): ranks that exchange through Open MPI's shared-memory transport,
     modelled as hosts of one rank, each with a private link to a crossbar (no shared backbone).
     - bw 5GBps: bench/measure.hpp's rates between two real ranks here, 4.7 GB/s one way and
       5.3 GB/s each way while both send (composite_bench, 4 MP, 2026-12-16); SPLITDUPLEX lets the
       two directions go at once, as measured. SMPI's bandwidth factor 0.65 past 4 MiB
       (2026-12-20): `composite_scale --rates` by mpirun, three quiet runs, medians of each way
       while both send, 5.1-13 GB/s for 64 KB-4 MB messages (in cache) but 2.8-3.3 GB/s for
       8-64 MB ones, where the link as simulated gives 4.75: 3.1 / 4.75. With it the calibration's
       24 cases (1 and 4 MP) read 0.85-1.22 of the real runs, without it 0.64-1.13 the same hour.
       The VM's rate for large messages changes from day to day (5.3 on 2026-12-16).
     - lat 0.25us a link (0.5 us a route): shared-memory Open MPI's small-message latency, order of
       magnitude; the compositor's messages are megabytes, where it does not show.
     - speed 1Gf, equal to scripts/simulate's smpi/host-speed: a simulated rank's computation
       takes the time measured for it on this machine.
     Several ranks of one real machine also share its memory bandwidth, which this platform does
     not model: it is calibrated at 2 ranks only. -->
<platform version="4.1">
  <config>
    <prop id="smpi/bw-factor" value="0:1;4194304:0.65"/>
    <prop id="smpi/lat-factor" value="0:1"/>
  </config>
  <zone id="dev-vm" routing="Full">
    <prop id="model.latency" value="0.5e-6"/>
    <!-- The cost model's β: the simulated rate past 4 MiB (the bandwidth factor's), where a
         composite's bytes mostly go (binary swap at 4 MP: 42 of its 48 MB a rank in pieces of
         6 MB or more, at any rank count). -->
    <prop id="model.bandwidth" value="3.1e9"/>
    <!-- Under 4 MiB (the bandwidth factor 1) the link's rate less SMPI's cross traffic (each flow
         also takes 5 % of the reverse direction's capacity for its acknowledgements): 5 / 1.05 =
         4.76 GB/s; past it 0.65 of that, 3.1 GB/s, the β above. Direct send's pieces at 100
         ranks (0.48 MB) simulated 14.4 ms against 19.8 by the one β (+37 %, 2026-12-22). -->
    <prop id="model.small_bandwidth" value="4.76e9"/>
    <prop id="model.small_message" value="4194304"/>
    <cluster id="dev-vm-cluster" prefix="rank-" suffix="" radical="0-4095" speed="1Gf"
             bw="5GBps" lat="0.25us" sharing_policy="SPLITDUPLEX"/>
  </zone>
</platform>
