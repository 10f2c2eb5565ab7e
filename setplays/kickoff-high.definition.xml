<?xml version="1.0"?>
<SetplayDefinition>
  <Name>High-Level Kick-Off</Name>
  <Parameters>
    <Parameter Name="P_POSEX">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="P_POSEY">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="K_POSEX">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="K_POSEY">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="P_SHOOTX">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="P_SHOOTY">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="K_SHOOTX">
      <Value>0</Value>
    </Parameter>
    <Parameter Name="K_SHOOTY">
      <Value>0</Value>
    </Parameter>
  </Parameters>
</SetplayDefinition>
