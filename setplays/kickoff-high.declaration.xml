<?xml version="1.0"?>
<SetplayDeclaration>
  <Name>High-Level Kick-Off</Name>
  <Parameters>
    <Parameter Name="P_POSEX" Count="1"/>
    <Parameter Name="P_POSEY" Count="1"/>
    <Parameter Name="K_POSEX" Count="1"/>
    <Parameter Name="K_POSEY" Count="1"/>
    <Parameter Name="P_SHOOTX" Count="1"/>
    <Parameter Name="P_SHOOTY" Count="1"/>
    <Parameter Name="K_SHOOTX" Count="1"/>
    <Parameter Name="K_SHOOTY" Count="1"/>
  </Parameters>
  <Reward>Goal</Reward>
  <RewardParameters>
    <RewardParameter Name="SelfGoals" Value="-1"/>
    <RewardParameter Name="Goals" Value="1"/>
    <RewardParameter Name="TimeStartLoss" Value="10"/>
    <RewardParameter Name="LossPerSecond" Value="0.05"/>
    <RewardParameter Name="MaxZMultiplier" Value="1"/>
  </RewardParameters>
  <Players>
    <nao3d Number="11" Type="0"/>
    <nao3d Number="10" Type="4"/>
    <MagmaOffenburg Number="1"/>
    <MagmaOffenburg Number="2"/>
  </Players>
  <Optimization SyncMode="true" RealTime="false" SoccerRules="true" Command="(kickOff Left)" MaxTime="30"/>
</SetplayDeclaration>
