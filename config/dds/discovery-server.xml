<?xml version="1.0" encoding="UTF-8"?>
<!-- Discovery through a Fast DDS discovery server instead of multicast (networks without
     multicast, many hosts). Every armloop process is a CLIENT of the server at 127.0.0.1:11811;
     start it with `fastdds discovery -i 0 -l 127.0.0.1 -p 11811` (the launcher does this for
     --profile discovery-server), or copy this file and change the address for other hosts. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="armloop">
      <rtps>
        <!-- Up to 32 addresses kept per remote participant and endpoint (Fast DDS keeps 4): a
             plant or supervisor host on more networks than that (one segment per joint,
             container bridges) announces them all, and a peer that kept only the first 4 could
             not reach it on the others (docs/multi-host.md). -->
        <allocation>
          <remote_locators>
            <max_unicast_locators>32</max_unicast_locators>
            <max_multicast_locators>4</max_multicast_locators>
          </remote_locators>
        </allocation>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
