<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="DhtDriveCycle"
  guid="{8c2e5d17-4b9a-4f06-a3d1-6e0b7c92f845}"
  description="Drive cycle: a speed trace (WLTC class 3b by default) played as the target speed v_target"
  version="0.1.0"
  generationTool="dht fmi-layer 0.1.0"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="DhtDriveCycle"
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
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s" displayUnit="km/h"/>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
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
    <ScalarVariable name="v_target" valueReference="1" description="target speed of the trace at the FMU&apos;s time (linear interpolation, held outside the trace)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="v_target_accel" valueReference="2" description="slope of the trace at the FMU&apos;s time (0 outside the trace)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Acceleration" unit="m/s2"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="cycle_file" valueReference="10" description="speed trace" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="cycle_t_end" valueReference="20" description="time of the trace&apos;s last sample (the output is held after it)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="3"/>
      <Unknown index="2" dependencies="3"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
