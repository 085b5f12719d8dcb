<!-- stliod's Cyclone DDS configuration as installed (/etc/stlio/cyclonedds.xml, CYCLONEDDS_URI
     in the systemd unit). It ships on loopback: set the interface the sensors and the
     subscribers are on (NetworkInterface name="eth0", and drop the Peers list and
     AllowMulticast false for multicast discovery). Large clouds need a socket receive buffer
     of a few MB: raise net.core.rmem_max to at least 4194304 (sysctl) for the minimum below. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
      <MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="4MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
