<?xml version="1.0" encoding="UTF-8"?>
<!-- Companion computer + ground station on a LAN (or a wired/radio link) where multicast works.
     Discovery (SPDP) uses multicast; user data goes unicast, so a topic only crosses the link
     when a reader on the other side subscribes to it (see docs/deployment.md).

     The interface is chosen with an environment variable, expanded by Cyclone itself:
       SLIDER_DDS_IFACE = an interface address, or a subnet address such as 10.200.0.0
                          (Cyclone matches the interface whose network contains it);
                          default 10.200.0.0 (the address plan of scripts/netns_test.sh).
     Example: SLIDER_DDS_IFACE=192.168.1.0 launch_scripts/companion.sh --dds lan_multicast
     MaxMessageSize stays at the Cyclone default (14720 B): larger messages are fragmented by
     DDS itself rather than at IP level over a 1500-MTU link. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <!-- lo first: processes on one host keep talking (and can start) while the link is
             down; the link interface is optional for the same reason. -->
        <NetworkInterface name="lo" multicast="true"/>
        <NetworkInterface address="${SLIDER_DDS_IFACE:-10.200.0.0}" multicast="true" presence_required="false"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- ~10 processes per host (6 onboard + sim + tools, or ground station + probes) -->
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="1MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
