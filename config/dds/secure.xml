<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security (authentication PKI-DH, access control, AES-GCM-GMAC encryption) over UDPv4 only,
     simple discovery by multicast. For one armloop process per host: the host's identity is in
     /etc/armloop/pki (what scripts/make-pki OUTDIR puts in OUTDIR/<participant>/; each of those
     folders also holds this file with its own paths). docs/multi-host.md tells the set-up. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>armloop_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="armloop">
      <rtps>
        <userTransports><transport_id>armloop_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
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
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <propertiesPolicy>
          <properties>
            <property>
              <name>dds.sec.auth.plugin</name>
              <value>builtin.PKI-DH</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file:///etc/armloop/pki/ca.cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file:///etc/armloop/pki/identity.cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file:///etc/armloop/pki/identity.key.pem</value>
            </property>
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file:///etc/armloop/pki/ca.cert.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file:///etc/armloop/pki/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file:///etc/armloop/pki/permissions.p7s</value>
            </property>
            <property>
              <name>dds.sec.crypto.plugin</name>
              <value>builtin.AES-GCM-GMAC</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
    <!-- No shared memory means no data-sharing either (Fast DDS uses it between processes of
         one host whatever the transport): a writer killed while it notified its readers left
         the notification mutex locked, and the next reader to lock it aborted (boost
         interprocess_exception, "owner died without unlocking"; docs/faults.md). -->
    <data_writer profile_name="armloop">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="armloop">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
  </profiles>
</dds>
