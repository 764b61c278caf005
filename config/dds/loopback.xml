<?xml version="1.0" encoding="UTF-8"?>
<!-- Single host: every component on one machine, loopback only, multicast discovery on lo.
     Bigger fragments and socket buffers: a 240 KB scan arrives in ~0.1 ms instead of ~0.2 ms
     (TOOLCHAIN.md); safe on loopback only (a 1500-MTU link would fragment at IP level). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
      <SocketSendBufferSize min="2MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
