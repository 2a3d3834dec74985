<?xml version="1.0" encoding="UTF-8"?>
<!-- pls4d Cyclone DDS configuration for services spread over several hosts, one file for all of
     them: each host sets, before it starts its services,
       PLS4D_DDS_ADDRESS  its own address on the network the hosts share (e.g. 192.168.1.10)
       PLS4D_DDS_PEERS    the other hosts, as Cyclone peer elements, e.g.
                          <Peer address="192.168.1.11"/><Peer address="192.168.1.12"/>
       CYCLONEDDS_URI     file:///path/to/config/cyclonedds-multihost.xml
     (Cyclone expands ${...} from the environment.) Discovery is unicast to the peers, so it works
     where multicast does not (most clouds, VPNs, container networks). Everything else is as in
     cyclonedds.xml. scripts/multihost runs the chain over three network namespaces this way. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="${PLS4D_DDS_ADDRESS}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65000B</MaxMessageSize>
      <FragmentSize>64000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <!-- This host too: its own services find each other the same way. -->
      <Peers>
        <Peer address="${PLS4D_DDS_ADDRESS}"/>
      </Peers>
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
    <Sizing>
      <!-- Receive buffers in 256 KiB blocks: see cyclonedds.xml. -->
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
    <Internal>
      <!-- Received samples from a delivery queue, as in config/cyclonedds.xml (which says why). -->
      <SynchronousDeliveryPriorityThreshold>1</SynchronousDeliveryPriorityThreshold>
      <SocketReceiveBufferSize max="4MB"/>
      <SocketSendBufferSize max="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
