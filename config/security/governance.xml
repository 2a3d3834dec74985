<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security governance of pls4d's domains (template: scripts/security fills in the public
     topics' rule from its public option, then signs it with the permissions CA).
     Pipeline topics (pls4d/*): only authenticated participants whose permissions allow it may
     read or write them; their data and discovery are encrypted. The public, ROS 2-shaped
     outputs (rt/pls4d/*): when open (the default) anyone may read them (a ROS 2 node without
     security; no pls4d service reads them, so nothing written there reaches the pipeline); when
     secured they are protected as the rest. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>@ALLOW_UNAUTHENTICATED@</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>rt/pls4d/*</topic_expression>
          <enable_discovery_protection>@PUBLIC_PROTECTED@</enable_discovery_protection>
          <enable_liveliness_protection>@PUBLIC_PROTECTED@</enable_liveliness_protection>
          <enable_read_access_control>@PUBLIC_PROTECTED@</enable_read_access_control>
          <enable_write_access_control>@PUBLIC_PROTECTED@</enable_write_access_control>
          <metadata_protection_kind>@PUBLIC_PROTECTION@</metadata_protection_kind>
          <data_protection_kind>@PUBLIC_PROTECTION@</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
