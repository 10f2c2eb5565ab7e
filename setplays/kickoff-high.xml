<?xml version="1.0"?>
<!-- The thesis's kick-off (ch. 4), high-level form (§4.3): the passer next
     to the ball passes back to the kicker, who shoots from outside the
     centre circle. 8 parameters, deltas on hand-picked bases: where passer
     and kicker start (P_POSEX/Y, K_POSEX/Y) and where each kicks the ball
     (P_SHOOTX/Y, K_SHOOTX/Y). The kicks use the skill's own approach.
     Options: the blocking wall of five that crouches after the pass (§4.7)
     or, since the rules came to penalize that, a wall that shadows the
     opponents. See docs/setplays.md. -->
<Setplay Name="High-Level Kick-Off" Id="1">
  <!-- Before the kick-off (and after we conceded) there is time to beam. -->
  <Trigger PlayMode="BeforeKickOff"/>
  <Trigger PlayMode="TheirGoal"/>
  <Trigger PlayMode="OurKickOff"/>
  <Options>
    <Option Name="CrouchWall" Enabled="false"/>
    <Option Name="ShadowWall" Enabled="false"/>
  </Options>
  <Parameters>
    <Parameter Name="P_POSEX" Base="-0.3"/>  <!-- passer start, from the ball -->
    <Parameter Name="P_POSEY" Base="0"/>
    <Parameter Name="K_POSEX" Base="-2.6"/>  <!-- kicker start, on the field -->
    <Parameter Name="K_POSEY" Base="-1.6"/>
    <Parameter Name="P_SHOOTX" Base="-2.3"/> <!-- pass target, outside the circle -->
    <Parameter Name="P_SHOOTY" Base="-1.45"/>
    <Parameter Name="K_SHOOTX" Base="15"/>   <!-- shot target: the goal's middle -->
    <Parameter Name="K_SHOOTY" Base="0"/>
  </Parameters>
  <Roles>
    <Role Name="passer" Choose="ClosestTo" Relative="Ball" X="-0.3" Y="0"/>
    <Role Name="kicker" Choose="ClosestTo" X="-2.6" Y="-1.6"/>
    <!-- the wall: a line just inside our half, leaving the shooting lane -->
    <Role Name="wall1" Choose="ClosestTo" X="-0.6" Y="-3.8" When="CrouchWall ShadowWall"/>
    <Role Name="wall2" Choose="ClosestTo" X="-0.6" Y="-3.0" When="CrouchWall ShadowWall"/>
    <Role Name="wall3" Choose="ClosestTo" X="-0.6" Y="1.2" When="CrouchWall ShadowWall"/>
    <Role Name="wall4" Choose="ClosestTo" X="-0.6" Y="2.0" When="CrouchWall ShadowWall"/>
    <Role Name="wall5" Choose="ClosestTo" X="-0.6" Y="2.8" When="CrouchWall ShadowWall"/>
  </Roles>

  <Step Name="position">
    <Do Role="passer"><MoveTo Relative="Ball" X="P_POSEX" Y="P_POSEY" Heading="Ball" Beam="true"/></Do>
    <Do Role="kicker"><MoveTo X="K_POSEX" Y="K_POSEY" Heading="Ball" Beam="true"/></Do>
    <Do Role="wall1"><MoveTo X="-0.6" Y="-3.8" Heading="0" Beam="true"/></Do>
    <Do Role="wall2"><MoveTo X="-0.6" Y="-3.0" Heading="0" Beam="true"/></Do>
    <Do Role="wall3"><MoveTo X="-0.6" Y="1.2" Heading="0" Beam="true"/></Do>
    <Do Role="wall4"><MoveTo X="-0.6" Y="2.0" Heading="0" Beam="true"/></Do>
    <Do Role="wall5"><MoveTo X="-0.6" Y="2.8" Heading="0" Beam="true"/></Do>
    <Transition To="pass"><PlayMode Is="OurKickOff"/></Transition>
  </Step>

  <Step Name="pass">
    <Do Role="passer"><PassTo X="P_SHOOTX" Y="P_SHOOTY"/></Do>
    <Do Role="kicker"><MoveTo X="K_POSEX" Y="K_POSEY" Heading="Ball"/></Do>
    <Do Role="wall1" When="CrouchWall"><Wait/></Do>
    <Do Role="wall2" When="CrouchWall"><Wait/></Do>
    <Do Role="wall3" When="CrouchWall"><Wait/></Do>
    <Do Role="wall4" When="CrouchWall"><Wait/></Do>
    <Do Role="wall5" When="CrouchWall"><Wait/></Do>
    <Do Role="wall1" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall2" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall3" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall4" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall5" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Transition To="receive" By="passer"><BallKicked Speed="0.5" Moved="0.3"/></Transition>
  </Step>

  <!-- The passer has touched the ball: it may not again (protocol.md §8). -->
  <Step Name="receive">
    <Do Role="passer"><MoveTo X="-0.8" Y="1.0" Heading="Goal"/></Do>
    <Do Role="kicker"><MoveTo Relative="Ball" X="-0.3" Y="0" Heading="Goal"/></Do>
    <Do Role="wall1" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall2" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall3" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall4" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall5" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall1" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall2" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall3" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall4" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall5" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Transition To="shoot" By="kicker"><BallStopped Speed="0.3"/></Transition>
    <Transition To="shoot"><TimeInStep Seconds="4"/></Transition>
  </Step>

  <!-- No goal before the ball left the centre circle: the executor has the
       kicker dribble it out first if it stopped inside. -->
  <Step Name="shoot">
    <Do Role="passer"><MoveTo X="-0.8" Y="1.0" Heading="Goal"/></Do>
    <Do Role="kicker"><KickAtGoal X="K_SHOOTX" Y="K_SHOOTY"/></Do>
    <Do Role="wall1" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall2" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall3" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall4" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall5" When="CrouchWall"><Crouch/></Do>
    <Do Role="wall1" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall2" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall3" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall4" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Do Role="wall5" When="ShadowWall"><Mark Within="8" Distance="0.7"/></Do>
    <Transition End="Finish" By="kicker"><BallKicked Speed="1.5" Moved="3"/></Transition>
  </Step>

  <Abort>
    <PlayMode Is="TheirKickOff"/>
    <!-- a second touch by the passer gives them an indirect free kick -->
    <PlayMode Is="TheirFreeKick"/>
    <OpponentOnBall Distance="0.3"/>
    <TimeOut Seconds="25"/>
    <ParticipantDown Seconds="3" Roles="passer kicker"/>
  </Abort>
  <Finish>
    <Goal/>
    <BallOut XMin="-15" XMax="15" YMin="-10" YMax="10"/>
  </Finish>
</Setplay>
