<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="DhtCoordinatedController"
  instantiationToken="{9d2e7c14-6b3a-4f58-8c07-1e5a3b9d2c02}"
  description="DHT hybrid control unit: driver model, torque split and the coordinated E-to-H mode switch (adaptive fuzzy PI engine speed control, ADRC on the ISG, TM torque feedforward)"
  version="0.1.0"
  generationTool="dht fmi-layer 0.1.0"
  variableNamingConvention="flat">

  <CoSimulation
    modelIdentifier="DhtCoordinatedController"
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
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.54929658551372"/>
    </Unit>
    <Unit name="rpm">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit s="-3" rad="1"/>
    </Unit>
    <Unit name="s/rad">
      <BaseUnit s="1" rad="-1"/>
    </Unit>
    <Unit name="s2/rad">
      <BaseUnit s="2" rad="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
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
    <Unit name="N.m/m">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m.s/m">
      <BaseUnit kg="1" m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s2/N.m">
      <BaseUnit kg="-1" m="-2" rad="1"/>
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
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="AngularVelocity_rpm" quantity="AngularVelocity" unit="rpm"/>
    <Float64Type name="AngularJerk" quantity="AngularJerk" unit="rad/s3"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Area" quantity="Area" unit="m2"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s" displayUnit="km/h"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
    <Float64Type name="Jerk" quantity="Jerk" unit="m/s3"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg" nominal="1000.0"/>
    <Float64Type name="Density" quantity="Density" unit="kg/m3"/>
    <Float64Type name="MomentOfInertia" quantity="MomentOfInertia" unit="kg.m2"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m" nominal="100.0"/>
    <Float64Type name="TorqueRate" quantity="TorqueRate" unit="N.m/s" nominal="1000.0"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad" nominal="10000.0"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="Pressure" quantity="Pressure" unit="Pa" displayUnit="bar" nominal="1000000.0"/>
    <Float64Type name="Power" quantity="Power" unit="W" nominal="100000.0"/>
    <EnumerationType name="ClutchState" description="clutch C0 state: 0 open, 1 slipping, 2 locked">
      <Item name="open" value="0"/>
      <Item name="slipping" value="1"/>
      <Item name="locked" value="2"/>
    </EnumerationType>
    <EnumerationType name="SyncState" description="synchronizer S0 position: 0 neutral, 1 gear 1, 2 gear 2">
      <Item name="neutral" value="0"/>
      <Item name="gear1" value="1"/>
      <Item name="gear2" value="2"/>
    </EnumerationType>
    <EnumerationType name="EngineState" description="engine state: 0 stopped, 1 turning without combustion, 2 running">
      <Item name="stopped" value="0"/>
      <Item name="turning" value="1"/>
      <Item name="running" value="2"/>
    </EnumerationType>
    <EnumerationType name="ControllerMode" description="operating mode: 1 electric drive; 2 E-to-H trigger and engine cranking; 3 engine speed regulation; 4 clutch C0 locking and input-shaft synchronization; 5 synchronizer S0 engaging; 6 torque redistribution; 7 hybrid drive; 8 hybrid to electric; 9 upshift 1-2 in hybrid; 10 downshift 2-1 in hybrid; 11 switch or shift aborted (fuel cut, C0 open, S0 back to gear 1); 12 measurements lost (the TM drives on the driver&apos;s feedforward)">
      <Item name="electric" value="1"/>
      <Item name="trigger" value="2"/>
      <Item name="speedRegulation" value="3"/>
      <Item name="clutchLock" value="4"/>
      <Item name="syncEngage" value="5"/>
      <Item name="torqueRedistribution" value="6"/>
      <Item name="hybrid" value="7"/>
      <Item name="hybridToElectric" value="8"/>
      <Item name="upshift" value="9"/>
      <Item name="downshift" value="10"/>
      <Item name="abort" value="11"/>
      <Item name="measurementLost" value="12"/>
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
    <Float64 name="v_target" valueReference="1" description="cycle target speed (from the master)" causality="input" variability="continuous" declaredType="Velocity" unit="m/s" min="0.0" max="69.44444444444444" start="0.0"/>
    <Float64 name="v_veh_meas" valueReference="2" description="measured vehicle speed (plant v_veh_meas)" causality="input" variability="continuous" declaredType="Velocity" unit="m/s" start="0.0"/>
    <Float64 name="a_veh_meas" valueReference="3" description="measured vehicle acceleration (plant a_veh_meas)" causality="input" variability="continuous" declaredType="Acceleration" unit="m/s2" start="0.0"/>
    <Float64 name="w_eng_meas" valueReference="4" description="measured engine / clutch driving side speed" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="w_in_meas" valueReference="5" description="measured AMT input shaft / clutch driven side speed" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="w_out_meas" valueReference="6" description="measured AMT output shaft speed" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="p_clutch_meas" valueReference="7" description="measured clutch C0 pressure" causality="input" variability="continuous" declaredType="Pressure" unit="Pa" start="0.0"/>
    <Float64 name="T_eng_meas" valueReference="8" description="engine torque report of the ECU" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Enumeration name="clutch_state_meas" valueReference="9" description="measured C0 state: 0 open, 1 slipping, 2 locked" causality="input" variability="discrete" declaredType="ClutchState" min="0" max="2" start="0"/>
    <Enumeration name="sync_state_meas" valueReference="10" description="measured S0 state: 0 neutral, 1 gear 1, 2 gear 2" causality="input" variability="discrete" declaredType="SyncState" min="0" max="2" start="0"/>
    <Enumeration name="engine_state_meas" valueReference="11" description="measured engine state: 0 stopped, 1 turning unfired, 2 running" causality="input" variability="discrete" declaredType="EngineState" min="0" max="2" start="0"/>
    <Float64 name="T_isg_meas" valueReference="12" description="ISG torque report of its MCU" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="T_tm_meas" valueReference="13" description="TM torque report of its MCU" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Int32 name="alive_ecu" valueReference="14" description="alive counter of the engine ECU&apos;s frame (plant alive_ecu): not advancing = frame lost" causality="input" variability="discrete" min="0" max="15" start="0"/>
    <Int32 name="alive_mcu_isg" valueReference="15" description="alive counter of the ISG MCU&apos;s frame (plant alive_mcu_isg)" causality="input" variability="discrete" min="0" max="15" start="0"/>
    <Int32 name="alive_mcu_tm" valueReference="16" description="alive counter of the TM MCU&apos;s frame (plant alive_mcu_tm)" causality="input" variability="discrete" min="0" max="15" start="0"/>
    <Int32 name="alive_tcu" valueReference="17" description="alive counter of the TCU&apos;s frame (plant alive_tcu)" causality="input" variability="discrete" min="0" max="15" start="0"/>
    <Int32 name="alive_esc" valueReference="18" description="alive counter of the brake/ESC unit&apos;s frame (plant alive_esc)" causality="input" variability="discrete" min="0" max="15" start="0"/>
    <Float64 name="T_eng_req" valueReference="20" description="engine torque request" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Boolean name="ign_enable" valueReference="21" description="ignition / fuel enable" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="T_isg_req" valueReference="22" description="ISG torque request at its shaft" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="T_tm_req" valueReference="23" description="TM torque request at its shaft" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="p_clutch_cmd" valueReference="24" description="clutch C0 pressure command" causality="output" variability="continuous" initial="calculated" declaredType="Pressure" unit="Pa"/>
    <Enumeration name="sync_cmd" valueReference="25" description="S0 command: 0 neutral, 1 gear 1, 2 gear 2" causality="output" variability="discrete" initial="calculated" declaredType="SyncState" min="0" max="2"/>
    <Float64 name="T_brake_req" valueReference="26" description="friction brake torque request at the wheels" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Enumeration name="mode" valueReference="27" description="operating mode (codes of the type ControllerMode)" causality="output" variability="discrete" initial="calculated" declaredType="ControllerMode" min="1" max="12"/>
    <Float64 name="T_dem" valueReference="28" description="driver&apos;s wheel-torque demand" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="v_ref" valueReference="29" description="smoothed target speed the driver follows" causality="output" variability="continuous" initial="calculated" declaredType="Velocity" unit="m/s"/>
    <Float64 name="Ts" valueReference="100" description="sample period of the control law" causality="parameter" variability="fixed" initial="exact" declaredType="Time" unit="s" min="0.001" max="0.1" start="0.01"/>
    <Float64 name="i1" valueReference="101" description="ISG reduction (paper Table 1)" causality="parameter" variability="fixed" initial="exact" min="0.1" max="20.0" start="1.644"/>
    <Float64 name="i2" valueReference="102" description="TM reduction (paper Table 1)" causality="parameter" variability="fixed" initial="exact" min="0.1" max="20.0" start="2.024"/>
    <Float64 name="ig1" valueReference="103" description="AMT gear 1 (paper Table 1)" causality="parameter" variability="fixed" initial="exact" min="0.1" max="20.0" start="1.553"/>
    <Float64 name="ig2" valueReference="104" description="AMT gear 2 (paper Table 1)" causality="parameter" variability="fixed" initial="exact" min="0.1" max="20.0" start="0.873"/>
    <Float64 name="i0" valueReference="105" description="final drive (paper Table 2)" causality="parameter" variability="fixed" initial="exact" min="0.1" max="20.0" start="3.941"/>
    <Float64 name="I1" valueReference="106" description="engine side inertia J_e + J_cl (plant default)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0001" max="10.0" start="0.16499999999999998"/>
    <Float64 name="I2" valueReference="107" description="input side inertia J_cr + J_m1*i1^2 + J_si + J_ti (plant default)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" unit="kg.m2" min="0.0001" max="10.0" start="0.11259576"/>
    <Float64 name="T_eng_max" valueReference="108" description="engine torque limit (paper Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="1.0" max="2000.0" start="210.0"/>
    <Float64 name="T_isg_max" valueReference="109" description="ISG torque limit (paper Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="1.0" max="2000.0" start="150.0"/>
    <Float64 name="P_isg_max" valueReference="110" description="ISG power limit (plant assumption)" causality="parameter" variability="fixed" initial="exact" declaredType="Power" unit="W" min="1000.0" max="1000000.0" start="55000.0"/>
    <Float64 name="T_tm_max" valueReference="111" description="TM torque limit (paper Table 1)" causality="parameter" variability="fixed" initial="exact" declaredType="Torque" unit="N.m" min="1.0" max="2000.0" start="225.0"/>
    <Float64 name="P_tm_max" valueReference="112" description="TM power limit (plant assumption)" causality="parameter" variability="fixed" initial="exact" declaredType="Power" unit="W" min="1000.0" max="1000000.0" start="130000.0"/>
    <Float64 name="p_clutch_max" valueReference="113" description="clutch maximum pressure" causality="parameter" variability="fixed" initial="exact" declaredType="Pressure" unit="Pa" min="10000.0" max="10000000.0" start="1200000.0"/>
    <Float64 name="mu_clutch" valueReference="114" description="clutch friction coefficient for the capacity estimate" causality="parameter" variability="fixed" initial="exact" min="0.01" max="1.0" start="0.12"/>
    <Float64 name="A_clutch" valueReference="115" description="clutch piston area" causality="parameter" variability="fixed" initial="exact" declaredType="Area" unit="m2" min="0.0001" max="0.1" start="0.008"/>
    <Float64 name="R_clutch" valueReference="116" description="clutch mean friction radius" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" min="0.01" max="0.5" start="0.085"/>
    <Float64 name="N_clutch" valueReference="117" description="number of clutch friction surfaces" causality="parameter" variability="fixed" initial="exact" min="1.0" max="20.0" start="6.0"/>
    <Float64 name="tau_ref" valueReference="120" description="driver reference filter time constant (critically damped)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.01" max="10.0" start="0.35"/>
    <Float64 name="tau_slope" valueReference="121" description="low-pass of the target slope estimate" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.001" max="10.0" start="0.2"/>
    <Float64 name="t_lead" valueReference="122" description="lead on the target slope (2*tau_ref: no ramp lag)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="10.0" start="0.7"/>
    <Float64 name="kp_drv" valueReference="123" description="driver speed PI proportional gain (wheel torque)" causality="parameter" variability="tunable" initial="exact" unit="N.m.s/m" min="0.0" max="100000.0" start="700.0"/>
    <Float64 name="ki_drv" valueReference="124" description="driver speed PI integral gain (wheel torque)" causality="parameter" variability="tunable" initial="exact" unit="N.m/m" min="0.0" max="100000.0" start="350.0"/>
    <Float64 name="T_int_max_drv" valueReference="125" description="driver integral clamp" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="10000.0" start="600.0"/>
    <Float64 name="m_eq" valueReference="126" description="equivalent mass of the inertia feedforward" causality="parameter" variability="tunable" initial="exact" declaredType="Mass" unit="kg" min="100.0" max="100000.0" start="1975.0"/>
    <Float64 name="m_veh" valueReference="127" description="vehicle mass for the road-load feedforward (paper Table 2)" causality="parameter" variability="tunable" initial="exact" declaredType="Mass" unit="kg" min="100.0" max="100000.0" start="1889.0"/>
    <Float64 name="r_wheel" valueReference="128" description="wheel radius (paper Table 2)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" min="0.1" max="2.0" start="0.371"/>
    <Float64 name="f_roll" valueReference="129" description="rolling resistance coefficient (paper Table 2)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="0.5" start="0.014"/>
    <Float64 name="CdA" valueReference="130" description="drag coefficient times frontal area (paper Table 2)" causality="parameter" variability="tunable" initial="exact" declaredType="Area" unit="m2" min="0.0" max="20.0" start="1.068475"/>
    <Float64 name="rho_air" valueReference="131" description="air density" causality="parameter" variability="tunable" initial="exact" declaredType="Density" unit="kg/m3" min="0.5" max="2.0" start="1.2"/>
    <Float64 name="T_hold" valueReference="132" description="holding brake torque at standstill" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="10000.0" start="300.0"/>
    <Float64 name="j_stop" valueReference="133" description="soft-stop jerk" causality="parameter" variability="tunable" initial="exact" declaredType="Jerk" unit="m/s3" min="0.0" max="100.0" start="2.0"/>
    <Float64 name="j_dem" valueReference="248" description="tip-in / tip-out jerk: the driver&apos;s demand moves by at most j_dem*m_eq*r_wheel N.m/s (pedal filter; 0: off)" causality="parameter" variability="tunable" initial="exact" declaredType="Jerk" unit="m/s3" min="0.0" max="1000.0" start="5.0"/>
    <Float64 name="eng_share" valueReference="140" description="hybrid split: engine share of the positive demand" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.8"/>
    <Float64 name="T_eng_cap" valueReference="141" description="hybrid split: engine torque cap" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="2000.0" start="180.0"/>
    <Float64 name="isg_share_e" valueReference="142" description="electric split" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.2"/>
    <Float64 name="v_e2h" valueReference="150" description="E-to-H speed threshold (24.6 km/h: WLTC crossing at 606.85 s)" causality="parameter" variability="tunable" initial="exact" declaredType="Velocity" unit="m/s" min="0.0" max="25.0" start="6.833333333333334"/>
    <Float64 name="a_e2h" valueReference="151" description="E-to-H minimum reference acceleration" causality="parameter" variability="tunable" initial="exact" declaredType="Acceleration" unit="m/s2" min="-5.0" max="5.0" start="0.1"/>
    <Float64 name="T_dem_e2h" valueReference="152" description="E-to-H minimum wheel-torque demand" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="10000.0" start="300.0"/>
    <Float64 name="t_min_electric" valueReference="153" description="minimum dwell in electric before E-to-H" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="600.0" start="2.0"/>
    <Float64 name="v_h2e" valueReference="154" description="H-to-E below this speed in gear 1 (22 km/h, engine 960 rpm)" causality="parameter" variability="tunable" initial="exact" declaredType="Velocity" unit="m/s" min="0.0" max="25.0" start="6.111111111111111"/>
    <Float64 name="v_abort" valueReference="155" description="abort an unfinished E-to-H below this speed" causality="parameter" variability="tunable" initial="exact" declaredType="Velocity" unit="m/s" min="0.0" max="25.0" start="4.166666666666667"/>
    <Float64 name="v_up" valueReference="156" description="upshift 1-2 above this speed (50 km/h)" causality="parameter" variability="tunable" initial="exact" declaredType="Velocity" unit="m/s" min="0.0" max="35.0" start="13.88888888888889"/>
    <Float64 name="v_down" valueReference="157" description="downshift 2-1 below this speed (40 km/h)" causality="parameter" variability="tunable" initial="exact" declaredType="Velocity" unit="m/s" min="0.0" max="35.0" start="11.11111111111111"/>
    <Float64 name="t_min_hybrid" valueReference="158" description="minimum dwell in hybrid before a shift or H-to-E" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="600.0" start="1.0"/>
    <Float64 name="dn_c0" valueReference="159" description="clutch lock threshold (paper: 20 rpm)" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="1.0" max="500.0" start="20.0"/>
    <Float64 name="dn_s0" valueReference="160" description="synchronizer engage threshold (paper: 20 rpm)" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="1.0" max="500.0" start="20.0"/>
    <Float64 name="t_sync_settle" valueReference="161" description="S0 engaged this long before redistribution" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="5.0" start="0.02"/>
    <Float64 name="t_redist_max" valueReference="162" description="maximum duration of the redistribution" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.01" max="30.0" start="1.5"/>
    <Float64 name="t_crank_max" valueReference="163" description="crank timeout" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.1" max="30.0" start="1.5"/>
    <Float64 name="t_crank_retry" valueReference="164" description="minimum dwell in electric after a crank timeout before the next E-to-H attempt" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="600.0" start="20.0"/>
    <Float64 name="t_switch_max" valueReference="194" description="a switch still in stages 3-5, or a shift not done, this long after its start aborts to mode 11" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.1" max="60.0" start="1.6"/>
    <Float64 name="t_engage_max" valueReference="251" description="a switch or shift past t_switch_max whose sleeve has been moving into the target gear" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="10.0" start="0.3"/>
    <Float64 name="t_sync_max" valueReference="195" description="mode 11 gives up re-engaging S0 after this long and returns to electric drive on the TM alone" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="10.0" start="0.4"/>
    <Float64 name="t_frame_lost" valueReference="167" description="an ECU&apos;s frames missing (alive counter not advancing) this long: measurements lost, mode 12" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.02" max="10.0" start="0.1"/>
    <Float64 name="T_eng_rate" valueReference="170" description="engine request rate in redistribution and hybrid" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="600.0"/>
    <Float64 name="T_isg_rate" valueReference="171" description="ISG request rate in redistribution and hybrid" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="300.0"/>
    <Float64 name="T_eng_out_rate" valueReference="172" description="engine request rate when ramping out" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="400.0"/>
    <Float64 name="T_eng_settle_rate" valueReference="173" description="engine torque settled below this rate of its report" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="0.0" max="100000.0" start="80.0"/>
    <Float64 name="T_unload_tol" valueReference="174" description="S0 to neutral when the input-side torque is below this" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="5.0"/>
    <Float64 name="T_isg_unload_rate" valueReference="175" description="ISG unloading rate before neutral" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="3000.0"/>
    <Float64 name="p_lock_frac" valueReference="176" description="clutch pressure when locked, fraction of p_max" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="1.0"/>
    <Float64 name="p_lock_rate" valueReference="177" description="pressure rise rate to lock, fraction of p_max per s" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.01" max="1000.0" start="4.0"/>
    <Float64 name="T_release_rate" valueReference="165" description="mode 8 after the fuel cut" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="200.0"/>
    <Float64 name="release_margin" valueReference="166" description="mode 8 after the fuel cut: multiple of the engine&apos;s reported drag the clutch still carries when the release ramp starts" causality="parameter" variability="tunable" initial="exact" min="0.0" max="100.0" start="3.0"/>
    <Float64 name="t_crank_wait" valueReference="178" description="crank-pressure adaptation" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="5.0" start="0.15"/>
    <Float64 name="n_crank_turn" valueReference="179" description="crank-pressure adaptation: engine counts as turning from this measured speed (far below the 751 rpm ignition speed)" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="1000.0" start="30.0"/>
    <Float64 name="p_crank_rise_rate" valueReference="180" description="crank-pressure adaptation" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.0" max="100.0" start="0.3"/>
    <Float64 name="p_crank_max_frac" valueReference="181" description="crank-pressure adaptation" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.25"/>
    <Float64 name="k_ad" valueReference="182" description="active driveline damping on the TM, both strategies alike" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="t_ad_lead" valueReference="183" description="phase lead of the active damping signal (extrapolation of the twist rate by its backward difference)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.02"/>
    <Float64 name="t_ad_hold" valueReference="184" description="active damping stays on this long in hybrid after an E-to-H switch (linear fade over the last half)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="10.0" start="1.5"/>
    <Float64 name="T_ad_max" valueReference="185" description="limit of the active damping torque at the TM shaft" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="30.0"/>
    <Float64 name="t_eng_model_dead" valueReference="186" description="engine model of the TM fill: request-to-torque dead time (10 ms CAN + the engine&apos;s 50 ms)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.06"/>
    <Float64 name="tau_eng_model" valueReference="187" description="engine model of the TM fill: first-order lag of the engine torque" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="2.0" start="0.1"/>
    <Float64 name="t_fill_ahead" valueReference="188" description="TM fill horizon" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.02"/>
    <Float64 name="t_report_age" valueReference="189" description="age of the ECU&apos;s torque report when the HCU reads it (the fill corrects the model by the report at that age)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.01"/>
    <Float64 name="t_loop_nominal" valueReference="190" description="loop round trip" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.04"/>
    <Float64 name="t_loop_forget" valueReference="191" description="forgetting time of the online loop-delay estimate" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.01" max="1000.0" start="2.0"/>
    <Float64 name="T_lash_zone" valueReference="192" description="backlash crossing: half width of the band around zero wheel torque in which the demand&apos;s rate is limited" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="150.0"/>
    <Float64 name="dTdt_lash" valueReference="193" description="backlash crossing" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="0.0" max="1000000.0" start="1000.0"/>
    <Float64 name="dTdt_lash_exit" valueReference="198" description="backlash crossing" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="3000.0"/>
    <Float64 name="T_lash_inner" valueReference="199" description="backlash crossing" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="150.0"/>
    <Float64 name="dTdt_lash_inner" valueReference="241" description="backlash crossing" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="350.0"/>
    <Float64 name="t_lash_ramp" valueReference="242" description="backlash crossing" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="10.0" start="0.3"/>
    <Float64 name="t_sync_hold_loop" valueReference="196" description="S0 engagement" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.001" max="1.0" start="0.04"/>
    <Float64 name="pm_sync_hold" valueReference="197" description="S0 engagement" causality="parameter" variability="tunable" initial="exact" unit="deg" min="0.0" max="90.0" start="45.0"/>
    <Float64 name="t_jerk_path" valueReference="249" description="wheel-torque path of both controllers" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="5.0" start="0.0"/>
    <Float64 name="kp0" valueReference="200" description="fuzzy PI base proportional gain Kp0" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="100.0" start="1.0"/>
    <Float64 name="ki0" valueReference="201" description="fuzzy PI base integral gain Ki0" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" min="0.0" max="1000.0" start="6.0"/>
    <Float64 name="beta_p" valueReference="202" description="fuzzy PI: Kp = Kp0 + beta_p*dKp" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0.0" max="100.0" start="0.1"/>
    <Float64 name="beta_i" valueReference="203" description="fuzzy PI: Ki = Ki0 + beta_i*dKi" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" min="0.0" max="1000.0" start="0.5"/>
    <Float64 name="k_e" valueReference="204" description="fuzzy quantization factor of e onto [-6, 6]" causality="parameter" variability="tunable" initial="exact" unit="s/rad" min="0.0" max="100.0" start="0.2"/>
    <Float64 name="k_ec" valueReference="205" description="fuzzy quantization factor of ec onto [-6, 6]" causality="parameter" variability="tunable" initial="exact" unit="s2/rad" min="0.0" max="10.0" start="0.02"/>
    <Float64 name="T_eng_fpi_min" valueReference="206" description="fuzzy PI output lower limit" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="T_eng_fpi_max" valueReference="207" description="fuzzy PI output upper limit" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="1000.0" start="120.0"/>
    <Float64 name="adrc_r" valueReference="210" description="ADRC TD speed factor r" causality="parameter" variability="tunable" initial="exact" declaredType="AngularJerk" unit="rad/s3" min="1.0" max="10000000.0" start="5000.0"/>
    <Float64 name="adrc_h0" valueReference="211" description="ADRC TD filter factor h0 (3 Ts: halves the stage-4 synchronization tail of the paper&apos;s 6 Ts)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0001" max="1.0" start="0.03"/>
    <Float64 name="adrc_beta01" valueReference="212" description="ESO gain beta01 (3 w_o, w_o = 40 rad/s)" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.0" max="10000.0" start="120.0"/>
    <Float64 name="adrc_beta02" valueReference="213" description="ESO gain beta02 (3 w_o^2)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="10000000.0" start="4800.0"/>
    <Float64 name="adrc_beta03" valueReference="214" description="ESO gain beta03 (w_o^3)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1000000000.0" start="64000.0"/>
    <Float64 name="adrc_delta_eso" valueReference="215" description="ESO fal linear segment" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity" unit="rad/s" min="1e-6" max="100.0" start="1.0"/>
    <Float64 name="adrc_beta1" valueReference="216" description="NLSEF gain on e1" causality="parameter" variability="tunable" initial="exact" min="0.0" max="100000.0" start="200.0"/>
    <Float64 name="adrc_beta2" valueReference="217" description="NLSEF gain on e2" causality="parameter" variability="tunable" initial="exact" min="0.0" max="100000.0" start="25.0"/>
    <Float64 name="adrc_a1" valueReference="218" description="NLSEF exponent a1 (0 &lt; a1 &lt; 1)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.75"/>
    <Float64 name="adrc_a2" valueReference="219" description="NLSEF exponent a2 (&gt; 1)" causality="parameter" variability="tunable" initial="exact" min="1.0" max="10.0" start="1.25"/>
    <Float64 name="adrc_delta" valueReference="220" description="NLSEF fal linear segment" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity" unit="rad/s" min="1e-6" max="100.0" start="1.0"/>
    <Float64 name="adrc_b0" valueReference="221" description="ADRC b0 with C0 open: i1/I2" causality="parameter" variability="tunable" initial="exact" unit="rad/s2/N.m" min="0.001" max="10000.0" start="14.600905042960765"/>
    <Float64 name="adrc_t_delay" valueReference="245" description="loop delay the ADRC&apos;s observer compensates" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="1.0" start="0.03"/>
    <Float64 name="adrc_b0_locked" valueReference="222" description="ADRC b0 with C0 locked: i1/(I1+I2)" causality="parameter" variability="tunable" initial="exact" unit="rad/s2/N.m" min="0.001" max="10000.0" start="5.922280657312633"/>
    <Float64 name="T_isg_rate_max" valueReference="223" description="limit of the ADRC output (ISG torque rate)" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="10000000.0" start="5000.0"/>
    <Float64 name="p_crank_frac" valueReference="224" description="clutch pressure while cranking, fraction of p_max (paper: 10 %)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.1"/>
    <Float64 name="n_in_crank" valueReference="225" description="input-shaft speed held by the ISG while cranking" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="6000.0" start="800.0"/>
    <Float64 name="dn_crank_lead" valueReference="252" description="stage 2" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="6000.0" start="300.0"/>
    <Float64 name="n_crank_min" valueReference="253" description="stage 2: lowest input-shaft speed of the led crank (dn_crank_lead &gt; 0)" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity_rpm" unit="rpm" min="0.0" max="6000.0" start="650.0"/>
    <Float64 name="adrc_r_crank" valueReference="240" description="ADRC TD speed factor r in stages 2-3" causality="parameter" variability="tunable" initial="exact" declaredType="AngularJerk" unit="rad/s3" min="1.0" max="10000000.0" start="30000.0"/>
    <Float64 name="k_ff_clutch" valueReference="226" description="weight of the clutch-torque feedforward on the ISG" causality="parameter" variability="tunable" initial="exact" min="0.0" max="2.0" start="1.0"/>
    <Float64 name="T_eng_start" valueReference="227" description="engine request preset at ignition" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="20.0"/>
    <Float64 name="T_isg_neutral_tol" valueReference="246" description="stage 2: S0 is commanded to neutral once the ISG&apos;s own torque report is below this (the TM has taken its share over)" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="500.0" start="2.0"/>
    <Float64 name="t_unload_max" valueReference="247" description="stage 2" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" min="0.0" max="10.0" start="0.3"/>
    <Boolean name="eng_sync_assist" valueReference="236" description="true: once C0 is locked the fuzzy PI drives the engine toward ig*w_out (helps the ISG synchronize); false: toward w_in" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="T_eng_redist_rate" valueReference="237" description="engine request rate in stage 6 (the TM fills from the engine torque report)" causality="parameter" variability="tunable" initial="exact" declaredType="TorqueRate" unit="N.m/s" min="1.0" max="1000000.0" start="600.0"/>
    <Float64 name="T_eng_done_tol" valueReference="238" description="stage 6 ends when the engine report is within this fraction of its target share minus T_eng_loss_est" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.1"/>
    <Float64 name="T_eng_loss_est" valueReference="239" description="engine friction estimate: the ECU report (crankshaft torque) lies this much below the combustion request" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" min="0.0" max="200.0" start="15.0"/>
    <Boolean name="eng_engage_preload" valueReference="250" description="stage 5" causality="parameter" variability="fixed" initial="exact" start="true"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <InitialUnknown valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="21" dependencies=""/>
    <InitialUnknown valueReference="22" dependencies=""/>
    <InitialUnknown valueReference="23" dependencies=""/>
    <InitialUnknown valueReference="24" dependencies=""/>
    <InitialUnknown valueReference="25" dependencies=""/>
    <InitialUnknown valueReference="26" dependencies=""/>
    <InitialUnknown valueReference="27" dependencies=""/>
    <InitialUnknown valueReference="28" dependencies=""/>
    <InitialUnknown valueReference="29" dependencies="2"/>
  </ModelStructure>

</fmiModelDescription>
