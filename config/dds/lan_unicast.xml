<?xml version="1.0" encoding="UTF-8"?>
<!-- Companion computer + ground station on a link without (reliable) multicast, e.g. Wi-Fi:
     no multicast at all; discovery by unicast to the listed peers. Each host lists both
     addresses (its own lets processes on the same host find each other too).

     Environment variables, expanded by Cyclone:
       SLIDER_DDS_IFACE   interface address or subnet of the link   (default 10.200.0.0)
       SLIDER_DDS_PEER1   address of the companion computer          (default 10.200.0.1)
       SLIDER_DDS_PEER2   address of the ground station              (default 10.200.0.2)
     Example: SLIDER_DDS_IFACE=192.168.4.0 SLIDER_DDS_PEER1=192.168.4.10 \
              SLIDER_DDS_PEER2=192.168.4.20 launch_scripts/ground_station.sh --dds lan_unicast

     Cyclone 0.10.2: unicast discovery only works with ParticipantIndex auto (the default
     "none" discovers nothing); each process takes an index on its host and peers are probed
     on the ports of indices 0..MaxAutoParticipantIndex. 6 onboard components + sim + tools
     is ~10 per host: keep headroom (each index is one more unicast SPDP packet per peer). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="${SLIDER_DDS_IFACE:-10.200.0.0}" multicast="false"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>19</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${SLIDER_DDS_PEER1:-10.200.0.1}"/>
        <Peer address="${SLIDER_DDS_PEER2:-10.200.0.2}"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="1MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
