<?xml version="1.0"?>
<SetplayDeclaration>
  <Name>Pass and Kick</Name>
  <Parameters>
    <Parameter Name="PositionPasser" Count="2"/>
    <Parameter Name="PositionKicker" Count="2"/>
    <Parameter Name="PositionBallPass" Count="2"/>
    <Parameter Name="PositionBallKick" Count="2"/>
    <Parameter Name="KickParametersPasser" Count="8"/>
    <Parameter Name="KickParametersKicker" Count="8"/>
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
