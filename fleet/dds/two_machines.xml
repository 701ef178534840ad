<?xml version="1.0" encoding="UTF-8"?>
<!--
  two_machines.xml: AN EXAMPLE, used by neither shoal nor its tests. A Cyclone DDS configuration
  for running shoal across two machines on one network without multicast: each machine talks
  from its own address and finds the other by unicast discovery.

  Before use, replace the placeholder addresses 192.0.2.10 (machine A) and 192.0.2.20 (machine B),
  documentation addresses (RFC 5737) that lead nowhere, with your machines' own; on each machine
  NetworkInterface is that machine's address, and the two Peers are the same on both.

    machine A:  shoal run SCENARIO.yaml --dds 0 --dds-config two_machines.xml
    machine B:  shoal monitor --domain 0 --dds-config two_machines.xml

  Safety: anyone who can reach these machines' DDS ports (UDP 7400 + 250 * domain and up) can read
  every state and send any command: a DDS domain is a trust boundary. shoal run therefore refuses
  commands on any configuration but its own loopback one unless it is given --accept-commands.
  Give that only on a network you trust, or secure the domain with DDS Security (README.md,
  "Across machines").
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <!-- this machine's own address: 192.0.2.10 on machine A, 192.0.2.20 on machine B -->
      <Interfaces><NetworkInterface address="192.0.2.10"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.10"/>
        <Peer address="192.0.2.20"/>
      </Peers>
    </Discovery>
    <Internal><SocketReceiveBufferSize min="4MB"/></Internal>
  </Domain>
</CycloneDDS>
