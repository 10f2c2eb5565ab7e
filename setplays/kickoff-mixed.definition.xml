<?xml version="1.0"?>
<SetplayDefinition>
  <Name>Pass and Kick</Name>
  <Parameters>
    <Parameter Name="PositionPasser">
      <Value>0</Value>
      <Value>0</Value>
    </Parameter>
    <Parameter Name="PositionKicker">
      <Value>0</Value>
      <Value>0</Value>
    </Parameter>
    <Parameter Name="PositionBallPass">
      <Value>0</Value>
      <Value>0</Value>
    </Parameter>
    <Parameter Name="PositionBallKick">
      <Value>0</Value>
      <Value>0</Value>
    </Parameter>
    <Parameter Name="KickParametersPasser">
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
    </Parameter>
    <Parameter Name="KickParametersKicker">
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
      <Value>0</Value>
    </Parameter>
  </Parameters>
</SetplayDefinition>
