<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="DhtPlant"
  guid="{5b0f4a8e-2c71-4d3a-9e61-7a2d8c4f1b01}"
  description="P2+P3 two-speed DHT hybrid vehicle: engine, wet clutch C0, ISG, synchronizer S0, TM, final drive, compliant half shafts, road load, friction brake"
  version="0.1.0"
  generationTool="dht fmi-layer 0.1.0"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="DhtPlant"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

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
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </SimpleType>
    <SimpleType name="AngularVelocity_rpm">
      <Real quantity="AngularVelocity" unit="rpm"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Area">
      <Real quantity="Area" unit="m2"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s" displayUnit="km/h"/>
    </SimpleType>
    <SimpleType name="Velocity_kmh">
      <Real quantity="Velocity" unit="km/h"/>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg" nominal="1000.0"/>
    </SimpleType>
    <SimpleType name="Density">
      <Real quantity="Density" unit="kg/m3"/>
    </SimpleType>
    <SimpleType name="MomentOfInertia">
      <Real quantity="MomentOfInertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m" nominal="100.0"/>
    </SimpleType>
    <SimpleType name="TorqueRate">
      <Real quantity="TorqueRate" unit="N.m/s" nominal="1000.0"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad" nominal="10000.0"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="Pressure">
      <Real quantity="Pressure" unit="Pa" displayUnit="bar" nominal="1000000.0"/>
    </SimpleType>
    <SimpleType name="Energy">
      <Real quantity="Energy" unit="J" nominal="1000000.0"/>
    </SimpleType>
    <SimpleType name="Power">
      <Real quantity="Power" unit="W" nominal="100000.0"/>
    </SimpleType>
    <SimpleType name="SyncState" description="synchronizer S0 position: 0 neutral, 1 gear 1, 2 gear 2">
      <Integer min="0" max="2"/>
    </SimpleType>
    <SimpleType name="ClutchState" description="clutch C0 state: 0 open, 1 slipping, 2 locked">
      <Integer min="0" max="2"/>
    </SimpleType>
    <SimpleType name="EngineState" description="engine state: 0 stopped, 1 turning without combustion, 2 running">
      <Integer min="0" max="2"/>
    </SimpleType>
    <SimpleType name="AliveCounter" description="rolling alive counter of a CAN frame, 0 .. 15: frame k since the start carries k mod 16 (the start frame 0); the HCU keeps the counter of the last frame received">
      <Integer min="0" max="15"/>
    </SimpleType>
    <SimpleType name="SyncPhase" description="synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged">
      <Integer min="0" max="4"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Model events (state changes of the model during a step)"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusError" description="Messages with status fmi2Error or fmi2Fatal (always passed to the logger)"/>
    <Category name="logAll" description="Every category, plus a trace of the FMI function calls"/>
  </LogCategories>

  <DefaultExperiment startTime="0.0" stopTime="1800.0" stepSize="0.01"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="T_eng_req" valueReference="1" description="engine combustion torque request" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="ign_enable" valueReference="2" description="ignition/fuel enabled: the engine fires once faster than n_ign; false = fuel cut" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="T_isg_req" valueReference="3" description="ISG torque request at the ISG shaft" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="T_tm_req" valueReference="4" description="TM torque request at the TM shaft" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="p_clutch_cmd" valueReference="5" description="clutch C0 pressure command (0 .. p_clutch_max)" causality="input" variability="continuous">
      <Real declaredType="Pressure" unit="Pa" start="0.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="sync_cmd" valueReference="6" description="synchronizer S0 command: 0 neutral, 1 gear 1, 2 gear 2" causality="input" variability="discrete">
      <Integer declaredType="SyncState" min="0" max="2" start="1"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="T_brake_req" valueReference="7" description="friction brake torque request at the wheels (total, &gt;= 0)" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="v_veh" valueReference="100" description="vehicle speed r*w_wheel" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="a_veh" valueReference="101" description="vehicle acceleration: mean wheel acceleration over the last communication step, r*(w_wheel(t+h) - w_wheel(t))/h" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration" unit="m/s2"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="x_veh" valueReference="102" description="distance travelled" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Length" unit="m"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="w_eng" valueReference="103" description="engine / clutch driving side speed" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="w_in" valueReference="104" description="AMT input shaft / clutch driven side speed" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="w_out" valueReference="105" description="AMT output shaft speed" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="w_wheel" valueReference="106" description="wheel speed" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="w_isg" valueReference="107" description="ISG rotor speed i1*w_in" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="w_tm" valueReference="108" description="TM rotor speed i2*w_out" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="T_clutch" valueReference="109" description="torque transmitted by C0, positive from engine to input shaft (evaluation only)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="T_eng" valueReference="110" description="true engine crankshaft torque delivered" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="T_isg" valueReference="111" description="ISG torque delivered at its shaft" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="T_tm" valueReference="112" description="TM torque delivered at its shaft" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="T_brake" valueReference="113" description="friction brake torque applied at the wheels (magnitude)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="T_shaft" valueReference="114" description="half-shaft torque (both shafts) k0*theta0 + c0*dtheta0/dt" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="p_clutch" valueReference="115" description="actual clutch pressure after dead time and lag" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="clutch_state" valueReference="116" description="clutch C0: 0 open, 1 slipping, 2 locked" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="ClutchState" min="0" max="2"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="sync_state" valueReference="117" description="synchronizer S0: 0 neutral, 1 gear 1, 2 gear 2" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="SyncState" min="0" max="2"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="engine_state" valueReference="118" description="engine: 0 stopped, 1 turning without combustion, 2 running" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="EngineState" min="0" max="2"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="n_stall" valueReference="119" description="number of engine stalls since start" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="E_eng" valueReference="120" description="cumulative engine crankshaft work" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="E_isg" valueReference="121" description="cumulative ISG shaft work" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="E_tm" valueReference="122" description="cumulative TM shaft work" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="E_stored" valueReference="123" description="kinetic energy of all inertias and the vehicle plus half-shaft spring energy" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="E_road" valueReference="124" description="cumulative road-load work: aerodynamic drag, rolling resistance and the grade (negative while rolling downhill)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="E_brake" valueReference="125" description="cumulative friction brake loss" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="E_slip" valueReference="126" description="cumulative clutch slip loss" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="E_damp" valueReference="127" description="cumulative half-shaft damping loss" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="E_merge" valueReference="128" description="cumulative loss of the speed merges at clutch lock and synchronizer engagement" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="E_residual" valueReference="129" description="energy audit residual: sources - (E_stored - E_stored(start)) - losses" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="E_sync" valueReference="130" description="cumulative synchronizer cone slip loss" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="v_veh_meas" valueReference="140" description="measured vehicle speed (wheel speed sensors), t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="a_veh_meas" valueReference="141" description="measured vehicle acceleration" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration" unit="m/s2"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="w_eng_meas" valueReference="142" description="measured engine speed (ECU), t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="w_in_meas" valueReference="143" description="measured AMT input shaft speed (TCU), t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="w_out_meas" valueReference="144" description="measured AMT output shaft speed (TCU), t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="p_clutch_meas" valueReference="145" description="measured clutch pressure (TCU), t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="T_eng_meas" valueReference="146" description="ECU engine torque report, t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="T_isg_meas" valueReference="147" description="ISG torque report of its MCU, t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="T_tm_meas" valueReference="148" description="TM torque report of its MCU, t_meas_delay old" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="clutch_state_meas" valueReference="149" description="the TCU&apos;s clutch state" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="ClutchState" min="0" max="2"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="sync_state_meas" valueReference="150" description="measured synchronizer state (codes of sync_state), t_meas_delay old" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="SyncState" min="0" max="2"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="engine_state_meas" valueReference="151" description="measured engine state (codes of engine_state), t_meas_delay old" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="EngineState" min="0" max="2"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="alive_ecu" valueReference="152" description="alive counter of the engine ECU&apos;s last frame received" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="AliveCounter" min="0" max="15"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="alive_mcu_isg" valueReference="153" description="alive counter of the ISG MCU&apos;s last frame received (T_isg_meas): frame k carries k mod 16; not advancing = frame lost" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="AliveCounter" min="0" max="15"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="alive_mcu_tm" valueReference="154" description="alive counter of the TM MCU&apos;s last frame received (T_tm_meas): frame k carries k mod 16; not advancing = frame lost" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="AliveCounter" min="0" max="15"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="alive_tcu" valueReference="155" description="alive counter of the TCU&apos;s last frame received" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="AliveCounter" min="0" max="15"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="alive_esc" valueReference="156" description="alive counter of the brake/ESC unit&apos;s last frame received" causality="output" variability="discrete" initial="calculated">
      <Integer declaredType="AliveCounter" min="0" max="15"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="T_sync" valueReference="200" description="synchronizer S0 torque at the input shaft (0 in neutral)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="sync_phase" valueReference="201" description="synchronizer S0 phase: 0 neutral, 1 fork travel, 2 cone synchronizing, 3 dog engaging, 4 engaged" causality="local" variability="discrete" initial="calculated">
      <Integer declaredType="SyncPhase" min="0" max="4"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="clutch_fill" valueReference="202" description="fill fraction of the clutch C0 piston chamber (1: plates touching, pressure acts)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="T_eng_max" valueReference="1000" description="engine maximum torque; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="210.0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="n_ign" valueReference="1001" description="ignition speed; paper Section 3.4 (751 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="3000.0" start="751.0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="n_stall_limit" valueReference="1002" description="a running engine below this speed stalls; assumption: typical stall speed of a passenger-car gasoline engine" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="2000.0" start="400.0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="n_eng_max" valueReference="1003" description="rev limiter: no combustion torque above; assumption: usual gasoline engine limit" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="12000.0" start="6500.0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="T_eng_fric0" valueReference="1004" description="engine friction at low speed; design suggestion (docs/design.md section 3): 12-14 N.m below 750 rpm" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="200.0" start="12.0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="c_eng_fric" valueReference="1005" description="speed-proportional engine friction/pumping loss; assumption: gives 13.6 N.m at 750 rpm and about 25 N.m at 6000 rpm" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="10.0" start="0.02"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="T_eng_breakaway" valueReference="1006" description="engine breakaway friction at standstill (total); design suggestion (docs/design.md section 3): 20-40 N.m, middle chosen" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="30.0"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="w_eng_breakaway" valueReference="1007" description="speed over which the breakaway excess decays; assumption: about 30 rpm" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" min="0.0" max="100.0" start="3.0"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="T_eng_comp" valueReference="1008" description="amplitude of the compression pulses" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="200.0" start="20.0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="t_eng_dead" valueReference="1009" description="engine torque dead time" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.05"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="tau_eng" valueReference="1010" description="engine torque first-order lag; design suggestion (docs/design.md section 3): 0.1 s" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="2.0" start="0.1"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="T_eng_surge" valueReference="1011" description="ignition torque surge at the first firing, decaying exponentially" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="30.0"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="T_eng_report_err" valueReference="1013" description="relative error of the ECU&apos;s combustion torque estimate in T_eng_meas" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-0.5" max="0.5" start="0.03"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="T_eng_report_estimated" valueReference="1014" description="T_eng_meas is the ECU&apos;s model-based estimate (true) or the true crankshaft torque (false: the ideal preset)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="fault_engine_no_fire" valueReference="1015" description="fault: the engine turns but never fires (logged when it would have fired); off by default" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="tau_eng_surge" valueReference="1012" description="decay time of the ignition surge; assumption: the first few firings at 750-1000 rpm" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="2.0" start="0.08"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="mu_d" valueReference="1020" description="clutch dynamic friction coefficient; design suggestion (docs/design.md section 3): wet clutch" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.12"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="mu_s" valueReference="1021" description="clutch static friction coefficient" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.126"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="R_c" valueReference="1022" description="clutch equivalent friction radius; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" min="0.0" max="0.5" start="0.085"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="N_c" valueReference="1023" description="number of clutch friction pairs; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="20.0" start="6.0"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="A_c" valueReference="1024" description="clutch piston area; design suggestion (docs/design.md section 3) (capacity about 580 N.m at p_max)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Area" unit="m2" min="0.0" max="0.1" start="0.008"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="p_clutch_max" valueReference="1025" description="maximum clutch pressure; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="10000000.0" start="1200000.0"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="t_clutch_dead" valueReference="1026" description="clutch hydraulic dead time; design suggestion (docs/design.md section 3): 20 ms" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.02"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="tau_clutch" valueReference="1027" description="clutch hydraulic first-order lag; design suggestion (docs/design.md section 3): 30 ms" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.03"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="t_clutch_fill" valueReference="1029" description="fill time of the empty clutch piston chamber" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.08"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="k_mu_clutch" valueReference="1030" description="relative rise of the slipping friction coefficient from zero to high slip..." causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="0.15"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="w_mu_clutch" valueReference="1031" description="slip speed over which the friction coefficient rises; assumption: about 500 rpm" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" min="0.001" max="10000.0" start="50.0"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="fault_clutch_stuck_open" valueReference="1032" description="fault: the clutch carries no torque whatever the pressure (logged when pressure first acts); off by default" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="p_clutch_open" valueReference="1028" description="pressure below which the clutch is open" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="T_isg_max" valueReference="1040" description="ISG maximum torque; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="2000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="P_isg_max" valueReference="1041" description="ISG maximum power; assumption: 55 kW, base speed 3500 rpm, typical P2 ISG of this torque class" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Power" unit="W" min="0.0" max="1000000.0" start="55000.0"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="n_isg_max" valueReference="1042" description="ISG maximum speed (zero torque above); paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="30000.0" start="12000.0"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="tau_isg" valueReference="1043" description="ISG torque lag; design suggestion (docs/design.md section 3): 10 ms" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.01"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="t_isg_dead" valueReference="1048" description="ISG torque dead time in its MCU" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="0.1" start="0.005"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="dTdt_isg_max" valueReference="1049" description="ISG torque-rate limit of its MCU" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000000.0" start="8000.0"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="T_isg_report_err" valueReference="1150" description="relative error of the ISG MCU&apos;s torque estimate in T_isg_meas = T_isg*(1 + T_isg_report_err) + T_isg_report_offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-0.5" max="0.5" start="0.0"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="T_isg_report_offset" valueReference="1151" description="offset of the ISG MCU&apos;s torque estimate in T_isg_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="T_tm_max" valueReference="1044" description="TM maximum torque; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="2000.0" start="225.0"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="P_tm_max" valueReference="1045" description="TM maximum power; assumption: 130 kW, base speed about 5500 rpm, typical P3 traction motor of this torque class" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Power" unit="W" min="0.0" max="1000000.0" start="130000.0"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="n_tm_max" valueReference="1046" description="TM maximum speed (zero torque above); paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="30000.0" start="12000.0"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="tau_tm" valueReference="1047" description="TM torque lag; design suggestion (docs/design.md section 3): 10 ms" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.01"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="t_tm_dead" valueReference="1051" description="TM torque dead time in its MCU; assumption as t_isg_dead" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="0.1" start="0.005"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="dTdt_tm_max" valueReference="1052" description="TM torque-rate limit of its MCU; assumption as dTdt_isg_max" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000000.0" start="8000.0"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="T_tm_report_err" valueReference="1152" description="relative error of the TM MCU&apos;s torque estimate in T_tm_meas = T_tm*(1 + T_tm_report_err) + T_tm_report_offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="-0.5" max="0.5" start="0.0"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="T_tm_report_offset" valueReference="1153" description="offset of the TM MCU&apos;s torque estimate in T_tm_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="-50.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="i_g1" valueReference="1060" description="AMT gear 1 ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="20.0" start="1.553"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="i_g2" valueReference="1061" description="AMT gear 2 ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="20.0" start="0.873"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="dn_sync" valueReference="1062" description="largest speed difference across S0 at which a gear engages; paper Section 3.4 (20 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="t_sync_travel" valueReference="1066" description="fork travel of S0 from neutral to the cone" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.08"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="T_sync_cone" valueReference="1067" description="cone friction torque capacity of S0 at the input shaft" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="30.0"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="t_sync_dog" valueReference="1068" description="dog engagement time of S0 after synchronism; assumption: 40 ms" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.04"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="T_sync_release" valueReference="1069" description="largest torque through S0" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="1000000.0" start="10.0"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="t_sync_out" valueReference="1070" description="sleeve travel out of gear once unloaded; assumption: 20 ms" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.02"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="fault_sync_blocked" valueReference="1071" description="fault: the S0 sleeve never passes the blocker, no gear engages (logged); off by default" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="i1" valueReference="1063" description="ISG reduction ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="20.0" start="1.644"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="i2" valueReference="1064" description="TM reduction ratio; paper Table 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="20.0" start="2.024"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="i0" valueReference="1065" description="final drive ratio; paper Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="20.0" start="3.941"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="J_e" valueReference="1080" description="engine and flywheel inertia; design suggestion (docs/design.md section 3): cranks 0-751 rpm in about 0.3 s at 58 N.m" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.15"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="J_cl" valueReference="1081" description="clutch driving disc inertia; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.015"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="J_cr" valueReference="1082" description="clutch driven disc inertia; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.008"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="J_isg" valueReference="1083" description="ISG rotor inertia (J_m1, reflected with i1^2); design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.035"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="J_si_ti" valueReference="1084" description="input shaft plus transmission input inertia J_si + J_ti; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.01"/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="J_to_so" valueReference="1085" description="transmission output plus output shaft inertia J_to + J_so; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.018"/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="J_tm" valueReference="1086" description="TM rotor inertia (J_m2, reflected with i2^2); design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.05"/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="J_ra" valueReference="1087" description="rear axle / differential inertia; design suggestion (docs/design.md section 3)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="0.08"/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="J_w" valueReference="1088" description="inertia of the four wheels; design suggestion (docs/design.md section 3): 4 x 1.1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="MomentOfInertia" unit="kg.m2" min="0.0" max="100.0" start="4.4"/>
    </ScalarVariable>
    <!-- 125 -->
    <ScalarVariable name="k0" valueReference="1089" description="half-shaft stiffness (both shafts); design suggestion (docs/design.md section 3): shuffle mode 5-9 Hz" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" min="0.0" max="10000000.0" start="12000.0"/>
    </ScalarVariable>
    <!-- 126 -->
    <ScalarVariable name="c0" valueReference="1090" description="half-shaft damping (both shafts); design suggestion (docs/design.md section 3): damping ratio about 0.1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="100000.0" start="60.0"/>
    </ScalarVariable>
    <!-- 127 -->
    <ScalarVariable name="backlash" valueReference="1091" description="driveline backlash between output shaft and wheels, total free angle at the wheel side" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" min="0.0" max="0.2" start="0.017453292519943295"/>
    </ScalarVariable>
    <!-- 128 -->
    <ScalarVariable name="m" valueReference="1100" description="total vehicle mass; paper Table 2" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Mass" unit="kg" min="0.0" max="100000.0" start="1889.0"/>
    </ScalarVariable>
    <!-- 129 -->
    <ScalarVariable name="r" valueReference="1101" description="wheel rolling radius; paper Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" min="0.0" max="2.0" start="0.371"/>
    </ScalarVariable>
    <!-- 130 -->
    <ScalarVariable name="Cd" valueReference="1102" description="aerodynamic drag coefficient; paper Table 2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="2.0" start="0.395"/>
    </ScalarVariable>
    <!-- 131 -->
    <ScalarVariable name="A_front" valueReference="1103" description="frontal area; paper Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Area" unit="m2" min="0.0" max="20.0" start="2.705"/>
    </ScalarVariable>
    <!-- 132 -->
    <ScalarVariable name="f_roll" valueReference="1104" description="rolling resistance coefficient; paper Table 2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="0.0" max="0.5" start="0.014"/>
    </ScalarVariable>
    <!-- 133 -->
    <ScalarVariable name="rho_air" valueReference="1105" description="air density; design suggestion (docs/design.md section 3)" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Density" unit="kg/m3" min="0.0" max="2.0" start="1.2"/>
    </ScalarVariable>
    <!-- 134 -->
    <ScalarVariable name="g" valueReference="1106" description="gravitational acceleration; standard value" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Acceleration" unit="m/s2" min="0.0" max="20.0" start="9.81"/>
    </ScalarVariable>
    <!-- 135 -->
    <ScalarVariable name="grade" valueReference="1107" description="road grade, rise over run, positive uphill" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1" min="-0.3" max="0.3" start="0.0"/>
    </ScalarVariable>
    <!-- 136 -->
    <ScalarVariable name="t_cmd_delay" valueReference="1110" description="latency of every command from the HCU to the ECU/MCUs/TCU over CAN, in whole internal substeps" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="0.2" start="0.01"/>
    </ScalarVariable>
    <!-- 137 -->
    <ScalarVariable name="t_meas_delay" valueReference="1111" description="age of every *_meas output the HCU reads over CAN, in whole internal substeps; assumption: one 10 ms bus cycle" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="0.2" start="0.01"/>
    </ScalarVariable>
    <!-- 138 -->
    <ScalarVariable name="fault_meas_dropout_t" valueReference="1112" description="fault" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="-1.0" max="1000000.0" start="-1.0"/>
    </ScalarVariable>
    <!-- 139 -->
    <ScalarVariable name="t_can_frame" valueReference="1140" description="cycle of the measurement frames each ECU sends to the HCU..." causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="0.1" start="0.01"/>
    </ScalarVariable>
    <!-- 140 -->
    <ScalarVariable name="frame_loss_p" valueReference="1141" description="fault" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- 141 -->
    <ScalarVariable name="noise_seed" valueReference="1142" description="seed of the plant&apos;s random draws" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- 142 -->
    <ScalarVariable name="res_w_eng" valueReference="1160" description="resolution of the engine speed w_eng_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 143 -->
    <ScalarVariable name="res_w_in" valueReference="1161" description="resolution of the input-shaft speed w_in_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 144 -->
    <ScalarVariable name="res_w_out" valueReference="1162" description="resolution of the output-shaft speed w_out_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 145 -->
    <ScalarVariable name="res_v_veh" valueReference="1163" description="resolution of the vehicle speed v_veh_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity_kmh" unit="km/h" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- 146 -->
    <ScalarVariable name="res_p_clutch" valueReference="1164" description="resolution of the clutch pressure p_clutch_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 147 -->
    <ScalarVariable name="sigma_w_eng" valueReference="1165" description="standard deviation of the Gaussian noise on the engine speed w_eng_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 148 -->
    <ScalarVariable name="sigma_w_in" valueReference="1166" description="standard deviation of the Gaussian noise on the input-shaft speed w_in_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 149 -->
    <ScalarVariable name="sigma_w_out" valueReference="1167" description="standard deviation of the Gaussian noise on the output-shaft speed w_out_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 150 -->
    <ScalarVariable name="sigma_v_veh" valueReference="1168" description="standard deviation of the Gaussian noise on the vehicle speed v_veh_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity_kmh" unit="km/h" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- 151 -->
    <ScalarVariable name="sigma_p_clutch" valueReference="1169" description="standard deviation of the Gaussian noise on the clutch pressure p_clutch_meas" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 152 -->
    <ScalarVariable name="clutch_state_inferred" valueReference="1170" description="clutch_state_meas is the TCU&apos;s inference from its measurements" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 153 -->
    <ScalarVariable name="dn_clutch_lock" valueReference="1171" description="measured slip below which the TCU counts the clutch C0 as locked" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="500.0" start="10.0"/>
    </ScalarVariable>
    <!-- 154 -->
    <ScalarVariable name="t_clutch_lock_debounce" valueReference="1172" description="time the measured slip must stay below dn_clutch_lock before the TCU reports the clutch locked" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.04"/>
    </ScalarVariable>
    <!-- 155 -->
    <ScalarVariable name="p_clutch_kiss" valueReference="1173" description="kiss-point pressure" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="1000000.0" start="5000.0"/>
    </ScalarVariable>
    <!-- 156 -->
    <ScalarVariable name="t_brake_dead" valueReference="1130" description="friction brake dead time from the request reaching the brake unit to the first pressure rise" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="0.2" start="0.025"/>
    </ScalarVariable>
    <!-- 157 -->
    <ScalarVariable name="tau_brake" valueReference="1131" description="first-order lag of the applied brake torque" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="0.0" max="1.0" start="0.07"/>
    </ScalarVariable>
    <!-- 158 -->
    <ScalarVariable name="dTdt_brake_max" valueReference="1132" description="largest rate of change of the applied brake torque, rising and falling" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="TorqueRate" unit="N.m/s" min="0.0" max="1000000000.0" start="30000.0"/>
    </ScalarVariable>
    <!-- 159 -->
    <ScalarVariable name="fault_isg_derate" valueReference="1050" description="fault: ISG torque capability factor (1 healthy; logged when it first limits a request)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- 160 -->
    <ScalarVariable name="h_int" valueReference="1120" description="internal fixed step" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Time" unit="s" min="1e-5" max="0.001" start="0.001"/>
    </ScalarVariable>
    <!-- 161 -->
    <ScalarVariable name="v_start" valueReference="1121" description="vehicle speed at the start time (driveline turning with it, half shaft untwisted); assumption: at rest" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Velocity" unit="m/s" min="0.0" max="70.0" start="0.0"/>
    </ScalarVariable>
    <!-- 162 -->
    <ScalarVariable name="sync_start" valueReference="1122" description="synchronizer state at the start time (0 neutral, 1, 2); assumption: gear 1 as in electric drive" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="SyncState" min="0" max="2" start="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="9" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="10" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="11" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="12" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="13" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="14" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="15" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="16" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="17" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="18" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="19" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="20" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="21" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="22" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="23" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="24" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="25" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="26" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="27" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="28" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="29" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="30" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="31" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="32" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="33" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="34" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="35" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="36" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="37" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="38" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="39" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="40" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="41" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="42" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="43" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="44" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="45" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="46" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="47" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="48" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="49" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="50" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="51" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="52" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="53" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="54" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
      <Unknown index="55" dependencies="59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149 150 151 152 153 154 155 156 157 158 159 160 161 162"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
