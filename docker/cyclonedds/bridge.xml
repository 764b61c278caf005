<?xml version="1.0" encoding="UTF-8"?>
<!-- Containers on a Docker bridge network (docker/compose.yaml on a normal Docker host): one
     process per container, each with its own address on the bridge; discovery by multicast on
     the container's interface (a Linux bridge forwards multicast between its ports), user data
     unicast. SLIDER_DDS_IFNAME selects the interface (default eth0, the bridge-network
     interface inside a container). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${SLIDER_DDS_IFNAME:-eth0}" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="1MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
