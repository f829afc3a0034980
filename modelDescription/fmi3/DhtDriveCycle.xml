<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="DhtDriveCycle"
  instantiationToken="{8c2e5d17-4b9a-4f06-a3d1-6e0b7c92f845}"
  description="Drive cycle: a speed trace (WLTC class 3b by default) played as the target speed v_target"
  version="0.1.0"
  generationTool="dht fmi-layer 0.1.0"
  variableNamingConvention="flat">

  <CoSimulation
    modelIdentifier="DhtDriveCycle"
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s" displayUnit="km/h"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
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
    <Float64 name="v_target" valueReference="1" description="target speed of the trace at the FMU&apos;s time (linear interpolation, held outside the trace)" causality="output" variability="continuous" initial="calculated" declaredType="Velocity" unit="m/s"/>
    <Float64 name="v_target_accel" valueReference="2" description="slope of the trace at the FMU&apos;s time (0 outside the trace)" causality="output" variability="continuous" initial="calculated" declaredType="Acceleration" unit="m/s2"/>
    <String name="cycle_file" valueReference="10" description="speed trace" causality="parameter" variability="fixed" initial="exact"><Start value=""/></String>
    <Float64 name="cycle_t_end" valueReference="20" description="time of the trace&apos;s last sample (the output is held after it)" causality="local" variability="continuous" initial="calculated" declaredType="Time" unit="s"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies="10"/>
    <InitialUnknown valueReference="2" dependencies="10"/>
  </ModelStructure>

</fmiModelDescription>
