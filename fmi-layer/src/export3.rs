//! `export_fmu3!`: the `extern "C"` functions of FMI 3.0 (the common and
//! Co-Simulation functions implemented, every other function of the
//! standard's header exported and refusing with a logged fmi3Error) for
//! one model type.

/// Emit every `fmi3*` function of the FMI 3.0 header for a model type
/// implementing [`FmuModel`](crate::FmuModel), next to the `fmi2*` ones of
/// [`export_fmu!`](crate::export_fmu) (the names do not collide, so one
/// library serves both archives):
///
/// ```ignore
/// fmi_layer::export_fmu!(fmu_plant::DhtPlant);
/// fmi_layer::export_fmu3!(fmu_plant::DhtPlant);
/// ```
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        const _: () = {
            use $crate::ffi3::*;
            use $crate::state::FmiFn;

            #[no_mangle]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
                $crate::abi3::get_version()
            }

            $crate::__export_fmi3_functions! { $model;
                fmi3SetDebugLogging(instance: fmi3Instance, loggingOn: fmi3Boolean, nCategories: usize,
                    categories: *const fmi3String) -> fmi3Status
                    => $crate::abi3::set_debug_logging::<$model>(instance, loggingOn, nCategories, categories);
                fmi3InstantiateCoSimulation(
                    instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String,
                        visible: fmi3Boolean,
                    loggingOn: fmi3Boolean, eventModeUsed: fmi3Boolean, earlyReturnAllowed: fmi3Boolean,
                    requiredIntermediateVariables: *const fmi3ValueReference, nRequiredIntermediateVariables: usize,
                    instanceEnvironment: fmi3InstanceEnvironment, logMessage: Option<fmi3LogMessageCallback>,
                    intermediateUpdate: Option<fmi3IntermediateUpdateCallback>
                ) -> fmi3Instance
                    => $crate::abi3::instantiate_co_simulation::<$model>(instanceName, instantiationToken,
                        resourcePath, visible, loggingOn,
                        eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables,
                            nRequiredIntermediateVariables,
                        instanceEnvironment, logMessage, intermediateUpdate);
                fmi3InstantiateModelExchange(
                    instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String,
                        visible: fmi3Boolean,
                    loggingOn: fmi3Boolean, instanceEnvironment: fmi3InstanceEnvironment,
                        logMessage: Option<fmi3LogMessageCallback>
                ) -> fmi3Instance
                    => $crate::abi3::instantiate_other::<$model>("ModelExchange", instanceName, instanceEnvironment,
                        logMessage);
                fmi3InstantiateScheduledExecution(
                    instanceName: fmi3String, instantiationToken: fmi3String, resourcePath: fmi3String,
                        visible: fmi3Boolean,
                    loggingOn: fmi3Boolean, instanceEnvironment: fmi3InstanceEnvironment,
                        logMessage: Option<fmi3LogMessageCallback>,
                    clockUpdate: Option<fmi3ClockUpdateCallback>, lockPreemption: Option<fmi3LockPreemptionCallback>,
                    unlockPreemption: Option<fmi3UnlockPreemptionCallback>
                ) -> fmi3Instance
                    => $crate::abi3::instantiate_other::<$model>("ScheduledExecution", instanceName,
                        instanceEnvironment, logMessage);
                fmi3FreeInstance(instance: fmi3Instance) -> () => $crate::abi::free_instance::<$model>(instance);

                fmi3EnterInitializationMode(instance: fmi3Instance, toleranceDefined: fmi3Boolean,
                    tolerance: fmi3Float64, startTime: fmi3Float64,
                    stopTimeDefined: fmi3Boolean, stopTime: fmi3Float64) -> fmi3Status
                    => $crate::abi3::enter_initialization_mode::<$model>(instance, toleranceDefined, tolerance,
                        startTime, stopTimeDefined, stopTime);
                fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi::exit_initialization_mode::<$model>(instance);
                fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3EnterEventMode",
                        "the FMU has no event mode (hasEventMode=\"false\")");
                fmi3Terminate(instance: fmi3Instance) -> fmi3Status => $crate::abi::terminate::<$model>(instance);
                fmi3Reset(instance: fmi3Instance) -> fmi3Status => $crate::abi::reset::<$model>(instance);

                fmi3GetFloat64(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Float64, nValues: usize) -> fmi3Status
                    => $crate::abi3::get_float64::<$model>(instance, vr, nvr, values, nValues);
                fmi3SetFloat64(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Float64, nValues: usize) -> fmi3Status
                    => $crate::abi3::set_float64::<$model>(instance, vr, nvr, values, nValues);
                fmi3GetInt32(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int32, nValues: usize) -> fmi3Status
                    => $crate::abi3::get_int32::<$model>(instance, vr, nvr, values, nValues);
                fmi3SetInt32(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int32, nValues: usize) -> fmi3Status
                    => $crate::abi3::set_int32::<$model>(instance, vr, nvr, values, nValues);
                fmi3GetBoolean(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Boolean, nValues: usize) -> fmi3Status
                    => $crate::abi3::get_boolean::<$model>(instance, vr, nvr, values, nValues);
                fmi3SetBoolean(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Boolean, nValues: usize) -> fmi3Status
                    => $crate::abi3::set_boolean::<$model>(instance, vr, nvr, values, nValues);
                fmi3GetString(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3String, nValues: usize) -> fmi3Status
                    => $crate::abi3::get_string::<$model>(instance, vr, nvr, values, nValues);
                fmi3SetString(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3String, nValues: usize) -> fmi3Status
                    => $crate::abi3::set_string::<$model>(instance, vr, nvr, values, nValues);

                fmi3GetFloat32(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Float32, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetReal, "fmi3GetFloat32", "Float32", vr,
                        nvr);
                fmi3GetInt8(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int8,
                    nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetInteger, "fmi3GetInt8", "Int8", vr,
                        nvr);
                fmi3GetUInt8(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt8, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetInteger, "fmi3GetUInt8", "UInt8", vr,
                        nvr);
                fmi3GetInt16(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int16, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetInteger, "fmi3GetInt16", "Int16", vr,
                        nvr);
                fmi3GetUInt16(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt16, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetInteger, "fmi3GetUInt16", "UInt16",
                        vr, nvr);
                fmi3GetUInt32(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt32, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetInteger, "fmi3GetUInt32", "UInt32",
                        vr, nvr);
                fmi3GetInt64(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int64, nValues: usize) -> fmi3Status
                    => $crate::abi3::get_int64::<$model>(instance, vr, nvr, values, nValues);
                fmi3GetUInt64(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt64, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetInteger, "fmi3GetUInt64", "UInt64",
                        vr, nvr);
                fmi3GetBinary(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetString, "fmi3GetBinary", "Binary", vr,
                        nvr);
                fmi3GetClock(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Clock) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::GetBoolean, "fmi3GetClock", "Clock", vr,
                        nvr);
                fmi3SetFloat32(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Float32, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetReal, "fmi3SetFloat32", "Float32", vr,
                        nvr);
                fmi3SetInt8(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int8, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetInteger, "fmi3SetInt8", "Int8", vr,
                        nvr);
                fmi3SetUInt8(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt8, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetInteger, "fmi3SetUInt8", "UInt8", vr,
                        nvr);
                fmi3SetInt16(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int16, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetInteger, "fmi3SetInt16", "Int16", vr,
                        nvr);
                fmi3SetUInt16(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt16, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetInteger, "fmi3SetUInt16", "UInt16",
                        vr, nvr);
                fmi3SetUInt32(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt32, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetInteger, "fmi3SetUInt32", "UInt32",
                        vr, nvr);
                fmi3SetInt64(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int64, nValues: usize) -> fmi3Status
                    => $crate::abi3::set_int64::<$model>(instance, vr, nvr, values, nValues);
                fmi3SetUInt64(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt64, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetInteger, "fmi3SetUInt64", "UInt64",
                        vr, nvr);
                fmi3SetBinary(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    valueSizes: *const usize, values: *const fmi3Binary, nValues: usize) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetString, "fmi3SetBinary", "Binary", vr,
                        nvr);
                fmi3SetClock(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Clock) -> fmi3Status
                    => $crate::abi3::no_such_type::<$model>(instance, FmiFn::SetBoolean, "fmi3SetClock", "Clock", vr,
                        nvr);

                fmi3GetNumberOfVariableDependencies(instance: fmi3Instance, valueReference: fmi3ValueReference,
                    nDependencies: *mut usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetNumberOfVariableDependencies", "the \
    dependencies are those of ModelStructure in modelDescription.xml");
                fmi3GetVariableDependencies(instance: fmi3Instance, dependent: fmi3ValueReference,
                    elementIndicesOfDependent: *mut usize,
                    independents: *mut fmi3ValueReference, elementIndicesOfIndependents: *mut usize,
                        dependencyKinds: *mut fmi3DependencyKind,
                    nDependencies: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetVariableDependencies", "the dependencies \
    are those of ModelStructure in modelDescription.xml");

                fmi3GetFMUState(instance: fmi3Instance,
                    FMUState: *mut fmi3FMUState) -> fmi3Status => $crate::abi::get_fmu_state::<$model>(instance,
                        FMUState);
                fmi3SetFMUState(instance: fmi3Instance,
                    FMUState: fmi3FMUState) -> fmi3Status => $crate::abi::set_fmu_state::<$model>(instance, FMUState);
                fmi3FreeFMUState(instance: fmi3Instance,
                    FMUState: *mut fmi3FMUState) -> fmi3Status => $crate::abi::free_fmu_state::<$model>(instance,
                        FMUState);
                fmi3SerializedFMUStateSize(instance: fmi3Instance, FMUState: fmi3FMUState,
                    size: *mut usize) -> fmi3Status
                    => $crate::abi::serialized_fmu_state_size::<$model>(instance, FMUState, size);
                fmi3SerializeFMUState(instance: fmi3Instance, FMUState: fmi3FMUState, serializedState: *mut fmi3Byte,
                    size: usize) -> fmi3Status
                    => $crate::abi::serialize_fmu_state::<$model>(instance, FMUState, serializedState.cast(), size);
                fmi3DeserializeFMUState(instance: fmi3Instance, serializedState: *const fmi3Byte, size: usize,
                    FMUState: *mut fmi3FMUState) -> fmi3Status
                    => $crate::abi::de_serialize_fmu_state::<$model>(instance, serializedState.cast(), size, FMUState);

                fmi3GetDirectionalDerivative(instance: fmi3Instance, unknowns: *const fmi3ValueReference,
                    nUnknowns: usize, knowns: *const fmi3ValueReference,
                    nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64,
                        nSensitivity: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetDirectionalDerivative", "the FMU does not \
    provide directional derivatives (providesDirectionalDerivatives=\"false\")");
                fmi3GetAdjointDerivative(instance: fmi3Instance, unknowns: *const fmi3ValueReference,
                    nUnknowns: usize, knowns: *const fmi3ValueReference,
                    nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64,
                        nSensitivity: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetAdjointDerivative", "the FMU does not \
    provide adjoint derivatives (providesAdjointDerivatives=\"false\")");
                fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3EnterConfigurationMode", "the FMU has no \
    structural parameters");
                fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3ExitConfigurationMode", "the FMU has no \
    structural parameters");
                fmi3GetIntervalDecimal(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetIntervalDecimal", "the FMU has no clocks");
                fmi3GetIntervalFraction(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
                    qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetIntervalFraction", "the FMU has no \
    clocks");
                fmi3GetShiftDecimal(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    shifts: *mut fmi3Float64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetShiftDecimal", "the FMU has no clocks");
                fmi3GetShiftFraction(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetShiftFraction", "the FMU has no clocks");
                fmi3SetIntervalDecimal(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    intervals: *const fmi3Float64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3SetIntervalDecimal", "the FMU has no clocks");
                fmi3SetIntervalFraction(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3SetIntervalFraction", "the FMU has no \
    clocks");
                fmi3SetShiftDecimal(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    shifts: *const fmi3Float64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3SetShiftDecimal", "the FMU has no clocks");
                fmi3SetShiftFraction(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3SetShiftFraction", "the FMU has no clocks");
                fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3EvaluateDiscreteStates", "the FMU has no \
    event mode");
                fmi3UpdateDiscreteStates(instance: fmi3Instance, discreteStatesNeedUpdate: *mut fmi3Boolean,
                    terminateSimulation: *mut fmi3Boolean,
                    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                        valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                    nextEventTimeDefined: *mut fmi3Boolean, nextEventTime: *mut fmi3Float64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3UpdateDiscreteStates", "the FMU has no event \
    mode");

                fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3EnterContinuousTimeMode", "Model Exchange is \
    not supported");
                fmi3CompletedIntegratorStep(instance: fmi3Instance, noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                    enterEventMode: *mut fmi3Boolean,
                    terminateSimulation: *mut fmi3Boolean) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3CompletedIntegratorStep", "Model Exchange is \
    not supported");
                fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3SetTime", "Model Exchange is not supported");
                fmi3SetContinuousStates(instance: fmi3Instance, continuousStates: *const fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3SetContinuousStates", "Model Exchange is not \
    supported");
                fmi3GetContinuousStateDerivatives(instance: fmi3Instance, derivatives: *mut fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetContinuousStateDerivatives", "Model \
    Exchange is not supported");
                fmi3GetEventIndicators(instance: fmi3Instance, eventIndicators: *mut fmi3Float64,
                    nEventIndicators: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetEventIndicators", "Model Exchange is not \
    supported");
                fmi3GetContinuousStates(instance: fmi3Instance, continuousStates: *mut fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetContinuousStates", "Model Exchange is not \
    supported");
                fmi3GetNominalsOfContinuousStates(instance: fmi3Instance, nominals: *mut fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetNominalsOfContinuousStates", "Model \
    Exchange is not supported");
                fmi3GetNumberOfEventIndicators(instance: fmi3Instance, nEventIndicators: *mut usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetNumberOfEventIndicators", "Model Exchange \
    is not supported");
                fmi3GetNumberOfContinuousStates(instance: fmi3Instance, nContinuousStates: *mut usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetNumberOfContinuousStates", "Model \
    Exchange is not supported");

                fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3EnterStepMode", "without event mode \
    fmi3ExitInitializationMode enters Step Mode itself");
                fmi3GetOutputDerivatives(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    orders: *const fmi3Int32, values: *mut fmi3Float64,
                    nValues: usize) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3GetOutputDerivatives", "output derivatives \
    are not provided (maxOutputDerivativeOrder=\"0\")");
                fmi3DoStep(instance: fmi3Instance, currentCommunicationPoint: fmi3Float64,
                    communicationStepSize: fmi3Float64,
                    noSetFMUStatePriorToCurrentPoint: fmi3Boolean, eventHandlingNeeded: *mut fmi3Boolean,
                        terminateSimulation: *mut fmi3Boolean,
                    earlyReturn: *mut fmi3Boolean, lastSuccessfulTime: *mut fmi3Float64) -> fmi3Status
                    => $crate::abi3::do_step::<$model>(instance, currentCommunicationPoint, communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                        eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime);
                fmi3ActivateModelPartition(instance: fmi3Instance, clockReference: fmi3ValueReference,
                    activationTime: fmi3Float64) -> fmi3Status
                    => $crate::abi3::unsupported::<$model>(instance, "fmi3ActivateModelPartition", "Scheduled \
    Execution is not supported");
            }
        };
    };
}

/// The `extern "C"` functions of [`export_fmu3!`]: for each entry
/// `fmi3X(params) -> result => body;` a `#[no_mangle]` function running
/// `body` (a call into `fmi_layer::abi3` or `fmi_layer::abi`). Not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($model:ty; $($c_name:ident($($arg:ident: $arg_ty:ty),* $(,)?) -> $ret:ty => $body:expr;)*) => {
        $(
            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, unused_variables, clippy::not_unsafe_ptr_arg_deref,
                clippy::too_many_arguments, clippy::unused_unit)]
            pub extern "C" fn $c_name($($arg: $arg_ty),*) -> $ret {
                unsafe { $body }
            }
        )*
    };
}
