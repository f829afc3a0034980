<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="DhtPlant"
  instantiationToken="{5b0f4a8e-2c71-4d3a-9e61-7a2d8c4f1b01}"
  description="P2+P3 two-speed DHT hybrid vehicle: engine, wet clutch C0, ISG, synchronizer S0, TM, final drive, compliant half shafts, road load, friction brake"
  version="0.1.0"
  generationTool="dht fmi-layer 0.1.0"
  variableNamingConvention="flat">

  <CoSimulation
    modelIdentifier="DhtPlant"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    hasEventMode="false"
    canReturnEarlyAfterIntermediateUpdate="false"/>

  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.2957795130823"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.54929658551372"/>
    </Unit>
    <Unit name="rpm">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="km/h">
      <BaseUnit m="1" s="-1" factor="0.2777777777777778"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="AngularVelocity_rpm" quantity="AngularVelocity" unit="rpm"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Area" quantity="Area" unit="m2"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s" displayUnit="km/h"/>
    <Float64Type name="Velocity_kmh" quantity="Velocity" unit="km/h"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg" nominal="1000.0"/>
    <Float64Type name="Density" quantity="Density" unit="kg/m3"/>
    <Float64Type name="MomentOfInertia" quantity="MomentOfInertia" unit="kg.m2"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m" nominal="100.0"/>
    <Float64Type name="TorqueRate" quantity="TorqueRate" unit="N.m/s" nominal="1000.0"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad" nominal="10000.0"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="Pressure" quantity="Pressure" unit="Pa" displayUnit="bar" nominal="1000000.0"/>
    <Float64Type name="Energy" quantity="Energy" unit="J" nominal="1000000.0"/>
    <Float64Type name="Power" quantity="Power" unit="W" nominal="100000.0"/>
    <EnumerationType name="SyncState" description="synchronizer S0 position: 0 neutral, 1 gear 1, 2 gear 2">
      <Item name="neutral" value="0"/>
      <Item name="gear1" value="1"/>
      <Item name="gear2" value="2"/>
    </EnumerationType>
    <EnumerationType name="ClutchState" description="clutch C0 state: 0 open, 1 slipping, 2 locked">
      <Item name="open" value="0"/>
      <Item name="slipping" value="1"/>
      <Item name="locked" value="2"/>
    </EnumerationType>
    <EnumerationType name="EngineState" description="engine state: 0 stopped, 1 turning without combustion, 2 running">
      <Item name="stopped" value="0"/>
      <Item name="turning" value="1"/>
      <Item name="running" value="2"/>
    </EnumerationType>
    <Int32Type name="AliveCounter" description="rolling alive counter of a CAN frame, 0 .. 15: frame k since the start carries k mod 16 (the start frame 0); the HCU keeps the counter of the last frame received" min="0" max="15"/>
    <EnumerationType name="SyncPhase" description="synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged">
      <Item name="neutral" value="0"/>
      <Item name="forkTravel" value="1"/>
      <Item name="coneSynchronizing" value="2"/>
      <Item name="dogEngaging" value="3"/>
      <Item name="engaged" value="4"/>
    </EnumerationType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Model events (state changes of the model during a step)"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusError" description="Messages with status fmi2Error or fmi2Fatal (always passed to the logger)"/>
    <Category name="logAll" description="Every category, plus a trace of the FMI function calls"/>
  </LogCategories>

  <DefaultExperiment startTime="0.0" stopTime="1800.0" stepSize="0.01"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" description="simulation time" causality="independent" variability="continuous" declaredType="Time" unit="s"/>
    <Float64 name="T_eng_req" valueReference="1" description="engine combustion torque request" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Boolean name="ign_enable" valueReference="2" description="ignition/fuel enabled: the engine fires once faster than n_ign; false = fuel cut" causality="input" variability="discrete" start="false"/>
    <Float64 name="T_isg_req" valueReference="3" description="ISG torque request at the ISG shaft" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="T_tm_req" valueReference="4" description="TM torque request at the TM shaft" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="p_clutch_cmd" valueReference="5" description="clutch C0 pressure command (0 .. p_clutch_max)" causality="input" variability="continuous" declaredType="Pressure" unit="Pa" start="0.0"/>
    <Enumeration name="sync_cmd" valueReference="6" description="synchronizer S0 command: 0 neutral, 1 gear 1, 2 gear 2" causality="input" variability="discrete" declaredType="SyncState" min="0" max="2" start="1"/>
    <Float64 name="T_brake_req" valueReference="7" description="friction brake torque request at the wheels (total, &gt;= 0)" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="v_veh" valueReference="100" description="vehicle speed r*w_wheel" causality="output" variability="continuous" initial="calculated" declaredType="Velocity" unit="m/s"/>
    <Float64 name="a_veh" valueReference="101" description="vehicle acceleration: mean wheel acceleration over the last communication step, r*(w_wheel(t+h) - w_wheel(t))/h" causality="output" variability="continuous" initial="calculated" declaredType="Acceleration" unit="m/s2"/>
    <Float64 name="x_veh" valueReference="102" description="distance travelled" causality="output" variability="continuous" initial="calculated" declaredType="Length" unit="m"/>
    <Float64 name="w_eng" valueReference="103" description="engine / clutch driving side speed" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_in" valueReference="104" description="AMT input shaft / clutch driven side speed" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_out" valueReference="105" description="AMT output shaft speed" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_wheel" valueReference="106" description="wheel speed" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_isg" valueReference="107" description="ISG rotor speed i1*w_in" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_tm" valueReference="108" description="TM rotor speed i2*w_out" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="T_clutch" valueReference="109" description="torque transmitted by C0, positive from engine to input shaft (evaluation only)" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_eng" valueReference="110" description="true engine crankshaft torque delivered" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_isg" valueReference="111" description="ISG torque delivered at its shaft" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_tm" valueReference="112" description="TM torque delivered at its shaft" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_brake" valueReference="113" description="friction brake torque applied at the wheels (magnitude)" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_shaft" valueReference="114" description="half-shaft torque (both shafts) k0*theta0 + c0*dtheta0/dt" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="p_clutch" valueReference="115" description="actual clutch pressure after dead time and lag" causality="output" variability="continuous" initial="calculated" declaredType="Pressure" unit="Pa"/>
    <Enumeration name="clutch_state" valueReference="116" description="clutch C0: 0 open, 1 slipping, 2 locked" causality="output" variability="discrete" initial="calculated" declaredType="ClutchState" min="0" max="2"/>
    <Enumeration name="sync_state" valueReference="117" description="synchronizer S0: 0 neutral, 1 gear 1, 2 gear 2" causality="output" variability="discrete" initial="calculated" declaredType="SyncState" min="0" max="2"/>
    <Enumeration name="engine_state" valueReference="118" description="engine: 0 stopped, 1 turning without combustion, 2 running" causality="output" variability="discrete" initial="calculated" declaredType="EngineState" min="0" max="2"/>
    <Int32 name="n_stall" valueReference="119" description="number of engine stalls since start" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="E_eng" valueReference="120" description="cumulative engine crankshaft work" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_isg" valueReference="121" description="cumulative ISG shaft work" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_tm" valueReference="122" description="cumulative TM shaft work" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_stored" valueReference="123" description="kinetic energy of all inertias and the vehicle plus half-shaft spring energy" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_road" valueReference="124" description="cumulative road-load work: aerodynamic drag, rolling resistance and the grade (negative while rolling downhill)" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_brake" valueReference="125" description="cumulative friction brake loss" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_slip" valueReference="126" description="cumulative clutch slip loss" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_damp" valueReference="127" description="cumulative half-shaft damping loss" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_merge" valueReference="128" description="cumulative loss of the speed merges at clutch lock and synchronizer engagement" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_residual" valueReference="129" description="energy audit residual: sources - (E_stored - E_stored(start)) - losses" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="E_sync" valueReference="130" description="cumulative synchronizer cone slip loss" causality="output" variability="continuous" initial="calculated" declaredType="Energy" unit="J"/>
    <Float64 name="v_veh_meas" valueReference="140" description="measured vehicle speed (wheel speed sensors), t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="Velocity" unit="m/s"/>
    <Float64 name="a_veh_meas" valueReference="141" description="measured vehicle acceleration" causality="output" variability="continuous" initial="calculated" declaredType="Acceleration" unit="m/s2"/>
    <Float64 name="w_eng_meas" valueReference="142" description="measured engine speed (ECU), t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_in_meas" valueReference="143" description="measured AMT input shaft speed (TCU), t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="w_out_meas" valueReference="144" description="measured AMT output shaft speed (TCU), t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="p_clutch_meas" valueReference="145" description="measured clutch pressure (TCU), t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="Pressure" unit="Pa"/>
    <Float64 name="T_eng_meas" valueReference="146" description="ECU engine torque report, t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_isg_meas" valueReference="147" description="ISG torque report of its MCU, t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_tm_meas" valueReference="148" description="TM torque report of its MCU, t_meas_delay old" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Enumeration name="clutch_state_meas" valueReference="149" description="the TCU&apos;s clutch state" causality="output" variability="discrete" initial="calculated" declaredType="ClutchState" min="0" max="2"/>
    <Enumeration name="sync_state_meas" valueReference="150" description="measured synchronizer state (codes of sync_state), t_meas_delay old" causality="output" variability="discrete" initial="calculated" declaredType="SyncState" min="0" max="2"/>
    <Enumeration name="engine_state_meas" valueReference="151" description="measured engine state (codes of engine_state), t_meas_delay old" causality="output" variability="discrete" initial="calculated" declaredType="EngineState" min="0" max="2"/>
    <Int32 name="alive_ecu" valueReference="152" description="alive counter of the engine ECU&apos;s last frame received" causality="output" variability="discrete" initial="calculated" declaredType="AliveCounter" min="0" max="15"/>
    <Int32 name="alive_mcu_isg" valueReference="153" description="alive counter of the ISG MCU&apos;s last frame received (T_isg_meas): frame k carries k mod 16; not advancing = frame lost" causality="output" variability="discrete" initial="calculated" declaredType="AliveCounter" min="0" max="15"/>
    <Int32 name="alive_mcu_tm" valueReference="154" description="alive counter of the TM MCU&apos;s last frame received (T_tm_meas): frame k carries k mod 16; not advancing = frame lost" causality="output" variability="discrete" initial="calculated" declaredType="AliveCounter" min="0" max="15"/>
    <Int32 name="alive_tcu" valueReference="155" description="alive counter of the TCU&apos;s last frame received" causality="output" variability="discrete" initial="calculated" declaredType="AliveCounter" min="0" max="15"/>
    <Int32 name="alive_esc" valueReference="156" description="alive counter of the brake/ESC unit&apos;s last frame received" causality="output" variability="discrete" initial="calculated" declaredType="AliveCounter" min="0" max="15"/>
    <Float64 name="T_sync" valueReference="200" description="synchronizer S0 torque at the input shaft (0 in neutral)" causality="local" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Enumeration name="sync_phase" valueReference="201" description="synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged" causality="local" variability="discrete" initial="calculated" declaredType="SyncPhase" min="0" max="4"/>
    <Float64 name="clutch_fill" valueReference="202" description="fill fraction of the clutch C0 piston chamber (1: plates touching, pressure acts)" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="T_eng_max" valueReference="1000" description="engine maximum torque; paper Table 1" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="210.0"/>
    <Float64 name="n_ign" valueReference="1001" description="ignition speed; paper Section 3.4 (751 rpm)" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="3000.0" start="751.0"/>
    <Float64 name="n_stall_limit" valueReference="1002" description="a running engine below this speed stalls; assumption: typical stall speed of a passenger-car gasoline engine" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="2000.0" start="400.0"/>
    <Float64 name="n_eng_max" valueReference="1003" description="rev limiter: no combustion torque above; assumption: usual gasoline engine limit" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="12000.0" start="6500.0"/>
    <Float64 name="T_eng_fric0" valueReference="1004" description="engine friction at low speed; design suggestion (docs/design.md section 3): 12-14 N.m below 750 rpm" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="200.0" start="12.0"/>
    <Float64 name="c_eng_fric" valueReference="1005" description="speed-proportional engine friction/pumping loss; assumption: gives 13.6 N.m at 750 rpm and about 25 N.m at 6000 rpm" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="10.0" start="0.02"/>
    <Float64 name="T_eng_breakaway" valueReference="1006" description="engine breakaway friction at standstill (total); design suggestion (docs/design.md section 3): 20-40 N.m, middle chosen" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="30.0"/>
    <Float64 name="w_eng_breakaway" valueReference="1007" description="speed over which the breakaway excess decays; assumption: about 30 rpm" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" min="0.0" max="100.0" start="3.0"/>
    <Float64 name="T_eng_comp" valueReference="1008" description="amplitude of the compression pulses" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="200.0" start="20.0"/>
    <Float64 name="t_eng_dead" valueReference="1009" description="engine torque dead time" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.05"/>
    <Float64 name="tau_eng" valueReference="1010" description="engine torque first-order lag; design suggestion (docs/design.md section 3): 0.1 s" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="2.0" start="0.1"/>
    <Float64 name="T_eng_surge" valueReference="1011" description="ignition torque surge at the first firing, decaying exponentially" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="30.0"/>
    <Float64 name="T_eng_report_err" valueReference="1013" description="relative error of the ECU&apos;s combustion torque estimate in T_eng_meas" causality="parameter" variability="fixed" initial="exact" unit="1" min="-0.5" max="0.5" start="0.03"/>
    <Boolean name="T_eng_report_estimated" valueReference="1014" description="T_eng_meas is the ECU&apos;s model-based estimate (true) or the true crankshaft torque (false: the ideal preset)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="fault_engine_no_fire" valueReference="1015" description="fault: the engine turns but never fires (logged when it would have fired); off by default" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="tau_eng_surge" valueReference="1012" description="decay time of the ignition surge; assumption: the first few firings at 750-1000 rpm" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="2.0" start="0.08"/>
    <Float64 name="mu_d" valueReference="1020" description="clutch dynamic friction coefficient; design suggestion (docs/design.md section 3): wet clutch" causality="parameter" variability="tunable" initial="exact" unit="1" min="0.0" max="1.0" start="0.12"/>
    <Float64 name="mu_s" valueReference="1021" description="clutch static friction coefficient" causality="parameter" variability="tunable" initial="exact" unit="1" min="0.0" max="1.0" start="0.126"/>
    <Float64 name="R_c" valueReference="1022" description="clutch equivalent friction radius; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" min="0.0" max="0.5" start="0.085"/>
    <Float64 name="N_c" valueReference="1023" description="number of clutch friction pairs; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="20.0" start="6.0"/>
    <Float64 name="A_c" valueReference="1024" description="clutch piston area; design suggestion (docs/design.md section 3) (capacity about 580 N.m at p_max)" causality="parameter" variability="fixed" initial="exact" declaredType="Area" unit="m2" min="0.0" max="0.1" start="0.008"/>
    <Float64 name="p_clutch_max" valueReference="1025" description="maximum clutch pressure; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="Pressure" unit="Pa" min="0.0" max="10000000.0" start="1200000.0"/>
    <Float64 name="t_clutch_dead" valueReference="1026" description="clutch hydraulic dead time; design suggestion (docs/design.md section 3): 20 ms" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.02"/>
    <Float64 name="tau_clutch" valueReference="1027" description="clutch hydraulic first-order lag; design suggestion (docs/design.md section 3): 30 ms" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.03"/>
    <Float64 name="t_clutch_fill" valueReference="1029" description="fill time of the empty clutch piston chamber" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.08"/>
    <Float64 name="k_mu_clutch" valueReference="1030" description="relative rise of the slipping friction coefficient from zero to high slip..." causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="2.0" start="0.15"/>
    <Float64 name="w_mu_clutch" valueReference="1031" description="slip speed over which the friction coefficient rises; assumption: about 500 rpm" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" min="0.001" max="10000.0" start="50.0"/>
    <Boolean name="fault_clutch_stuck_open" valueReference="1032" description="fault: the clutch carries no torque whatever the pressure (logged when pressure first acts); off by default" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="p_clutch_open" valueReference="1028" description="pressure below which the clutch is open" causality="parameter" variability="fixed" initial="exact" declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="1000.0"/>
    <Float64 name="T_isg_max" valueReference="1040" description="ISG maximum torque; paper Table 1" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="2000.0" start="150.0"/>
    <Float64 name="P_isg_max" valueReference="1041" description="ISG maximum power; assumption: 55 kW, base speed 3500 rpm, typical P2 ISG of this torque class" causality="parameter" variability="fixed" initial="exact" declaredType="Power" unit="W" min="0.0" max="1000000.0" start="55000.0"/>
    <Float64 name="n_isg_max" valueReference="1042" description="ISG maximum speed (zero torque above); paper Table 1" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="30000.0" start="12000.0"/>
    <Float64 name="tau_isg" valueReference="1043" description="ISG torque lag; design suggestion (docs/design.md section 3): 10 ms" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.01"/>
    <Float64 name="t_isg_dead" valueReference="1048" description="ISG torque dead time in its MCU" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="0.1" start="0.005"/>
    <Float64 name="dTdt_isg_max" valueReference="1049" description="ISG torque-rate limit of its MCU" causality="parameter" variability="fixed" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000000.0" start="8000.0"/>
    <Float64 name="T_isg_report_err" valueReference="1150" description="relative error of the ISG MCU&apos;s torque estimate in T_isg_meas = T_isg*(1 + T_isg_report_err) + T_isg_report_offset" causality="parameter" variability="fixed" initial="exact" unit="1" min="-0.5" max="0.5" start="0.0"/>
    <Float64 name="T_isg_report_offset" valueReference="1151" description="offset of the ISG MCU&apos;s torque estimate in T_isg_meas" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="-50.0" max="50.0" start="0.0"/>
    <Float64 name="T_tm_max" valueReference="1044" description="TM maximum torque; paper Table 1" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="2000.0" start="225.0"/>
    <Float64 name="P_tm_max" valueReference="1045" description="TM maximum power; assumption: 130 kW, base speed about 5500 rpm, typical P3 traction motor of this torque class" causality="parameter" variability="fixed" initial="exact" declaredType="Power" unit="W" min="0.0" max="1000000.0" start="130000.0"/>
    <Float64 name="n_tm_max" valueReference="1046" description="TM maximum speed (zero torque above); paper Table 1" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="30000.0" start="12000.0"/>
    <Float64 name="tau_tm" valueReference="1047" description="TM torque lag; design suggestion (docs/design.md section 3): 10 ms" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.01"/>
    <Float64 name="t_tm_dead" valueReference="1051" description="TM torque dead time in its MCU; assumption as t_isg_dead" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="0.1" start="0.005"/>
    <Float64 name="dTdt_tm_max" valueReference="1052" description="TM torque-rate limit of its MCU; assumption as dTdt_isg_max" causality="parameter" variability="fixed" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000000.0" start="8000.0"/>
    <Float64 name="T_tm_report_err" valueReference="1152" description="relative error of the TM MCU&apos;s torque estimate in T_tm_meas = T_tm*(1 + T_tm_report_err) + T_tm_report_offset" causality="parameter" variability="fixed" initial="exact" unit="1" min="-0.5" max="0.5" start="0.0"/>
    <Float64 name="T_tm_report_offset" valueReference="1153" description="offset of the TM MCU&apos;s torque estimate in T_tm_meas" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="-50.0" max="50.0" start="0.0"/>
    <Float64 name="i_g1" valueReference="1060" description="AMT gear 1 ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="20.0" start="1.553"/>
    <Float64 name="i_g2" valueReference="1061" description="AMT gear 2 ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="20.0" start="0.873"/>
    <Float64 name="dn_sync" valueReference="1062" description="largest speed difference across S0 at which a gear engages; paper Section 3.4 (20 rpm)" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="1000.0" start="20.0"/>
    <Float64 name="t_sync_travel" valueReference="1066" description="fork travel of S0 from neutral to the cone" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.08"/>
    <Float64 name="T_sync_cone" valueReference="1067" description="cone friction torque capacity of S0 at the input shaft" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="30.0"/>
    <Float64 name="t_sync_dog" valueReference="1068" description="dog engagement time of S0 after synchronism; assumption: 40 ms" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.04"/>
    <Float64 name="T_sync_release" valueReference="1069" description="largest torque through S0" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="1000000.0" start="10.0"/>
    <Float64 name="t_sync_out" valueReference="1070" description="sleeve travel out of gear once unloaded; assumption: 20 ms" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.02"/>
    <Boolean name="fault_sync_blocked" valueReference="1071" description="fault: the S0 sleeve never passes the blocker, no gear engages (logged); off by default" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="i1" valueReference="1063" description="ISG reduction ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="20.0" start="1.644"/>
    <Float64 name="i2" valueReference="1064" description="TM reduction ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="20.0" start="2.024"/>
    <Float64 name="i0" valueReference="1065" description="final drive ratio; paper Table 2" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="20.0" start="3.941"/>
    <Float64 name="J_e" valueReference="1080" description="engine and flywheel inertia; design suggestion (docs/design.md section 3): cranks 0-751 rpm in about 0.3 s at 58 N.m" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.15"/>
    <Float64 name="J_cl" valueReference="1081" description="clutch driving disc inertia; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.015"/>
    <Float64 name="J_cr" valueReference="1082" description="clutch driven disc inertia; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.008"/>
    <Float64 name="J_isg" valueReference="1083" description="ISG rotor inertia (J_m1, reflected with i1^2); design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.035"/>
    <Float64 name="J_si_ti" valueReference="1084" description="input shaft plus transmission input inertia J_si + J_ti; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.01"/>
    <Float64 name="J_to_so" valueReference="1085" description="transmission output plus output shaft inertia J_to + J_so; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.018"/>
    <Float64 name="J_tm" valueReference="1086" description="TM rotor inertia (J_m2, reflected with i2^2); design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.05"/>
    <Float64 name="J_ra" valueReference="1087" description="rear axle / differential inertia; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.08"/>
    <Float64 name="J_w" valueReference="1088" description="inertia of the four wheels; design suggestion (docs/design.md section 3): 4 x 1.1" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="4.4"/>
    <Float64 name="k0" valueReference="1089" description="half-shaft stiffness (both shafts); design suggestion (docs/design.md section 3): shuffle mode 5-9 Hz" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" min="0.0" max="10000000.0" start="12000.0"/>
    <Float64 name="c0" valueReference="1090" description="half-shaft damping (both shafts); design suggestion (docs/design.md section 3): damping ratio about 0.1" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="100000.0" start="60.0"/>
    <Float64 name="backlash" valueReference="1091" description="driveline backlash between output shaft and wheels, total free angle at the wheel side" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" min="0.0" max="0.2" start="0.017453292519943295"/>
    <Float64 name="m" valueReference="1100" description="total vehicle mass; paper Table 2" causality="parameter" variability="tunable" initial="exact" declaredType="Mass" unit="kg" min="0.0" max="100000.0" start="1889.0"/>
    <Float64 name="r" valueReference="1101" description="wheel rolling radius; paper Table 2" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" min="0.0" max="2.0" start="0.371"/>
    <Float64 name="Cd" valueReference="1102" description="aerodynamic drag coefficient; paper Table 2" causality="parameter" variability="tunable" initial="exact" unit="1" min="0.0" max="2.0" start="0.395"/>
    <Float64 name="A_front" valueReference="1103" description="frontal area; paper Table 2" causality="parameter" variability="fixed" initial="exact" declaredType="Area" unit="m2" min="0.0" max="20.0" start="2.705"/>
    <Float64 name="f_roll" valueReference="1104" description="rolling resistance coefficient; paper Table 2" causality="parameter" variability="tunable" initial="exact" unit="1" min="0.0" max="0.5" start="0.014"/>
    <Float64 name="rho_air" valueReference="1105" description="air density; design suggestion (docs/design.md section 3)" causality="parameter" variability="tunable" initial="exact" declaredType="Density" unit="kg/m3" min="0.0" max="2.0" start="1.2"/>
    <Float64 name="g" valueReference="1106" description="gravitational acceleration; standard value" causality="parameter" variability="fixed" initial="exact" declaredType="Acceleration" unit="m/s2" min="0.0" max="20.0" start="9.81"/>
    <Float64 name="grade" valueReference="1107" description="road grade, rise over run, positive uphill" causality="parameter" variability="tunable" initial="exact" unit="1" min="-0.3" max="0.3" start="0.0"/>
    <Float64 name="t_cmd_delay" valueReference="1110" description="latency of every command from the HCU to the ECU/MCUs/TCU over CAN, in whole internal substeps" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="0.2" start="0.01"/>
    <Float64 name="t_meas_delay" valueReference="1111" description="age of every *_meas output the HCU reads over CAN, in whole internal substeps; assumption: one 10 ms bus cycle" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="0.2" start="0.01"/>
    <Float64 name="fault_meas_dropout_t" valueReference="1112" description="fault" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="-1.0" max="1000000.0" start="-1.0"/>
    <Float64 name="t_can_frame" valueReference="1140" description="cycle of the measurement frames each ECU sends to the HCU..." causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="0.1" start="0.01"/>
    <Float64 name="frame_loss_p" valueReference="1141" description="fault" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="1.0" start="0.0"/>
    <Int32 name="noise_seed" valueReference="1142" description="seed of the plant&apos;s random draws" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="res_w_eng" valueReference="1160" description="resolution of the engine speed w_eng_meas" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    <Float64 name="res_w_in" valueReference="1161" description="resolution of the input-shaft speed w_in_meas" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    <Float64 name="res_w_out" valueReference="1162" description="resolution of the output-shaft speed w_out_meas" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    <Float64 name="res_v_veh" valueReference="1163" description="resolution of the vehicle speed v_veh_meas" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity_kmh" unit="km/h" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="res_p_clutch" valueReference="1164" description="resolution of the clutch pressure p_clutch_meas" causality="parameter" variability="fixed" initial="exact" declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="0.0"/>
    <Float64 name="sigma_w_eng" valueReference="1165" description="standard deviation of the Gaussian noise on the engine speed w_eng_meas" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    <Float64 name="sigma_w_in" valueReference="1166" description="standard deviation of the Gaussian noise on the input-shaft speed w_in_meas" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    <Float64 name="sigma_w_out" valueReference="1167" description="standard deviation of the Gaussian noise on the output-shaft speed w_out_meas" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    <Float64 name="sigma_v_veh" valueReference="1168" description="standard deviation of the Gaussian noise on the vehicle speed v_veh_meas" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity_kmh" unit="km/h" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="sigma_p_clutch" valueReference="1169" description="standard deviation of the Gaussian noise on the clutch pressure p_clutch_meas" causality="parameter" variability="fixed" initial="exact" declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="0.0"/>
    <Boolean name="clutch_state_inferred" valueReference="1170" description="clutch_state_meas is the TCU&apos;s inference from its measurements" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="dn_clutch_lock" valueReference="1171" description="measured slip below which the TCU counts the clutch C0 as locked" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="500.0" start="10.0"/>
    <Float64 name="t_clutch_lock_debounce" valueReference="1172" description="time the measured slip must stay below dn_clutch_lock before the TCU reports the clutch locked" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.04"/>
    <Float64 name="p_clutch_kiss" valueReference="1173" description="kiss-point pressure" causality="parameter" variability="fixed" initial="exact" declaredType="Pressure" unit="Pa" min="0.0" max="1000000.0" start="5000.0"/>
    <Float64 name="t_brake_dead" valueReference="1130" description="friction brake dead time from the request reaching the brake unit to the first pressure rise" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="0.2" start="0.025"/>
    <Float64 name="tau_brake" valueReference="1131" description="first-order lag of the applied brake torque" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.07"/>
    <Float64 name="dTdt_brake_max" valueReference="1132" description="largest rate of change of the applied brake torque, rising and falling" causality="parameter" variability="fixed" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="0.0" max="1000000000.0" start="30000.0"/>
    <Float64 name="fault_isg_derate" valueReference="1050" description="fault: ISG torque capability factor (1 healthy; logged when it first limits a request)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="h_int" valueReference="1120" description="internal fixed step" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="1e-5" max="0.001" start="0.001"/>
    <Float64 name="v_start" valueReference="1121" description="vehicle speed at the start time (driveline turning with it, half shaft untwisted); assumption: at rest" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" unit="m/s" min="0.0" max="70.0" start="0.0"/>
    <Enumeration name="sync_start" valueReference="1122" description="synchronizer state at the start time (0 neutral, 1, 2); assumption: gear 1 as in electric drive" causality="parameter" variability="fixed" initial="exact" declaredType="SyncState" min="0" max="2" start="1"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="100" dependencies=""/>
    <Output valueReference="101" dependencies=""/>
    <Output valueReference="102" dependencies=""/>
    <Output valueReference="103" dependencies=""/>
    <Output valueReference="104" dependencies=""/>
    <Output valueReference="105" dependencies=""/>
    <Output valueReference="106" dependencies=""/>
    <Output valueReference="107" dependencies=""/>
    <Output valueReference="108" dependencies=""/>
    <Output valueReference="109" dependencies=""/>
    <Output valueReference="110" dependencies=""/>
    <Output valueReference="111" dependencies=""/>
    <Output valueReference="112" dependencies=""/>
    <Output valueReference="113" dependencies=""/>
    <Output valueReference="114" dependencies=""/>
    <Output valueReference="115" dependencies=""/>
    <Output valueReference="116" dependencies=""/>
    <Output valueReference="117" dependencies=""/>
    <Output valueReference="118" dependencies=""/>
    <Output valueReference="119" dependencies=""/>
    <Output valueReference="120" dependencies=""/>
    <Output valueReference="121" dependencies=""/>
    <Output valueReference="122" dependencies=""/>
    <Output valueReference="123" dependencies=""/>
    <Output valueReference="124" dependencies=""/>
    <Output valueReference="125" dependencies=""/>
    <Output valueReference="126" dependencies=""/>
    <Output valueReference="127" dependencies=""/>
    <Output valueReference="128" dependencies=""/>
    <Output valueReference="129" dependencies=""/>
    <Output valueReference="130" dependencies=""/>
    <Output valueReference="140" dependencies=""/>
    <Output valueReference="141" dependencies=""/>
    <Output valueReference="142" dependencies=""/>
    <Output valueReference="143" dependencies=""/>
    <Output valueReference="144" dependencies=""/>
    <Output valueReference="145" dependencies=""/>
    <Output valueReference="146" dependencies=""/>
    <Output valueReference="147" dependencies=""/>
    <Output valueReference="148" dependencies=""/>
    <Output valueReference="149" dependencies=""/>
    <Output valueReference="150" dependencies=""/>
    <Output valueReference="151" dependencies=""/>
    <Output valueReference="152" dependencies=""/>
    <Output valueReference="153" dependencies=""/>
    <Output valueReference="154" dependencies=""/>
    <Output valueReference="155" dependencies=""/>
    <Output valueReference="156" dependencies=""/>
    <InitialUnknown valueReference="100" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="101" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="102" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="103" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="104" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="105" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="106" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="107" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="108" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="109" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="110" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="111" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="112" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="113" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="114" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="115" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="116" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="117" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="118" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="119" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="120" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="121" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="122" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="123" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="124" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="125" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="126" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="127" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="128" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="129" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="130" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="140" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="141" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="142" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="143" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="144" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="145" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="146" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="147" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="148" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="149" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="150" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="151" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="152" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="153" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="154" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="155" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
    <InitialUnknown valueReference="156" dependencies="1000 1001 1002 1003 1004 1005 1006 1007 1008 1009 1010 1011 1013 1014 1015 1012 1020 1021 1022 1023 1024 1025 1026 1027 1029 1030 1031 1032 1028 1040 1041 1042 1043 1048 1049 1150 1151 1044 1045 1046 1047 1051 1052 1152 1153 1060 1061 1062 1066 1067 1068 1069 1070 1071 1063 1064 1065 1080 1081 1082 1083 1084 1085 1086 1087 1088 1089 1090 1091 1100 1101 1102 1103 1104 1105 1106 1107 1110 1111 1112 1140 1141 1142 1160 1161 1162 1163 1164 1165 1166 1167 1168 1169 1170 1171 1172 1173 1130 1131 1132 1050 1120 1121 1122"/>
  </ModelStructure>

</fmiModelDescription>
