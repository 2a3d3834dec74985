<?xml version="1.0" encoding="UTF-8"?>
<!-- pls4d Cyclone DDS configuration: loopback only, sized for 2 MB scans.
     Used by every service and test (prepareTransport() points CYCLONEDDS_URI here unless set).
     To span machines: replace the interface and peers below. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <!-- Never the machine's eth0: all traffic stays on the loopback interface. -->
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Large samples: a 2 MB scan in 64 kB fragments (measured: defaults lose or stall). -->
      <MaxMessageSize>65000B</MaxMessageSize>
      <FragmentSize>64000B</FragmentSize>
    </General>
    <Discovery>
      <!-- Without multicast, unicast discovery to the local ports of each participant index. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- A killed service's readers are dropped after this long without its heartbeat (default
           10 s). Until then a reliable writer keeps waiting on their acknowledgements, so this is
           how long a crash downstream stalls the stream before the restarted service takes over. -->
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <Sizing>
      <!-- Each receive thread takes its buffers from Cyclone's pool in blocks of this size (default
           1 MiB) and frees a block once every message in it is delivered: with 1 MiB blocks a
           service's RSS moved in 1 MiB steps (heaptrack: nn_rmsg_new), 6-14% of a 13-18 MB
           service over scripts/soak. A block must still hold one chunk (128 KiB, which holds one
           64 kB fragment); a 2 MB scan simply spans more blocks. -->
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
    <Internal>
      <!-- Deliver received samples from a delivery queue, not on the thread that reads the socket
           (Cyclone's default). A reliable sample for a full reader is retried until it fits; on
           the socket thread that also stopped this process hearing the acknowledgements its own
           writers wait for, so a service whose input was full while it wrote could not finish
           the write: the closed loop stood still when scans came faster than it ran
           (BackpressureTest.AFullReaderDoesNotStopItsProcessFromHearingAcknowledgements).
           Writers have transport_priority 0, below this threshold, so none delivers synchronously. -->
      <SynchronousDeliveryPriorityThreshold>1</SynchronousDeliveryPriorityThreshold>
      <!-- 4 MB socket buffers for 2 MB scans, asked for with max, not min: a min above the
           kernel's cap (net.core.rmem_max / wmem_max, 208 KB on a stock kernel) makes
           participant creation fail, a max only gets less. prepareTransport() warns once with
           the sysctl to raise; scripts/setup raises it when run as root. -->
      <SocketReceiveBufferSize max="4MB"/>
      <SocketSendBufferSize max="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
