<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS on the FCS bus (docs/INTEROP.md): what a Cyclone DDS 0.10 participant needs to meet
  the Fast DDS services of config/qos/fcs_profiles.xml. Point CYCLONEDDS_URI at this file.
  The services talk UDP on 127.0.0.1 only and discover by unicast (no multicast), so Cyclone does
  the same: its participant takes a participant index of its own (the same port arithmetic as
  Fast DDS: 7400 + 250 * domain + 10 + 2 * index), so that the services' unicast announcements
  reach it, and announces itself to the indices 0..MaxAutoParticipantIndex on 127.0.0.1 (16
  indices, as the services' maxInitialPeersRange).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>15</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- As fcs-record: a moment without CPU must not overflow the kernel's default ~200 kB
           receive buffer, drop datagrams and lose samples the services' keep-last histories can
           no longer repair. Capped by net.core.rmem_max; "default" min: a smaller cap is no error. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
