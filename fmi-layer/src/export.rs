//! `export_fmu!`: the 34 `extern "C"` functions of FMI 2.0 Co-Simulation
//! for one model type.

/// Emit the 34 `fmi2*` functions of the FMI 2.0 Co-Simulation interface
/// for a model type implementing [`FmuModel`](crate::FmuModel). Invoke it
/// once, at the root of a `cdylib` crate:
///
/// ```ignore
/// fmi_layer::export_fmu!(fmu_plant::DhtPlant);
/// ```
///
/// Each function is a one-line wrapper around the generic body in
/// [`fmi_layer::abi`](crate::abi); the model crate itself needs no `unsafe`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use $crate::ffi::{
                fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real,
                fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
            };

            #[no_mangle]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                $crate::abi::get_types_platform()
            }

            #[no_mangle]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                $crate::abi::get_version()
            }

            // C name => body in fmi_layer::abi (C parameters) -> C result.
            $crate::__export_fmi2_functions! { $model;
                fmi2SetDebugLogging => set_debug_logging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize,
                    categories: *const fmi2String) -> fmi2Status;
                fmi2Instantiate => instantiate(
                    instanceName: fmi2String,
                    fmuType: fmi2Type,
                    fmuGUID: fmi2String,
                    fmuResourceLocation: fmi2String,
                    functions: *const fmi2CallbackFunctions,
                    visible: fmi2Boolean,
                    loggingOn: fmi2Boolean
                ) -> fmi2Component;
                fmi2FreeInstance => free_instance(c: fmi2Component);

                fmi2SetupExperiment => setup_experiment(
                    c: fmi2Component,
                    toleranceDefined: fmi2Boolean,
                    tolerance: fmi2Real,
                    startTime: fmi2Real,
                    stopTimeDefined: fmi2Boolean,
                    stopTime: fmi2Real
                ) -> fmi2Status;
                fmi2EnterInitializationMode => enter_initialization_mode(c: fmi2Component) -> fmi2Status;
                fmi2ExitInitializationMode => exit_initialization_mode(c: fmi2Component) -> fmi2Status;
                fmi2Terminate => terminate(c: fmi2Component) -> fmi2Status;
                fmi2Reset => reset(c: fmi2Component) -> fmi2Status;

                fmi2GetReal => get_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Real) -> fmi2Status;
                fmi2GetInteger => get_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBoolean => get_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetString => get_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2String) -> fmi2Status;
                fmi2SetReal => set_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Real) -> fmi2Status;
                fmi2SetInteger => set_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Integer) -> fmi2Status;
                fmi2SetBoolean => set_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Boolean) -> fmi2Status;
                fmi2SetString => set_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2String) -> fmi2Status;

                fmi2GetFMUstate => get_fmu_state(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SetFMUstate => set_fmu_state(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status;
                fmi2FreeFMUstate => free_fmu_state(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SerializedFMUstateSize => serialized_fmu_state_size(c: fmi2Component, FMUstate: fmi2FMUstate,
                    size: *mut usize) -> fmi2Status;
                fmi2SerializeFMUstate => serialize_fmu_state(c: fmi2Component, FMUstate: fmi2FMUstate,
                    serializedState: *mut fmi2Byte, size: usize) -> fmi2Status;
                fmi2DeSerializeFMUstate => de_serialize_fmu_state(
                    c: fmi2Component,
                    serializedState: *const fmi2Byte,
                    size: usize,
                    FMUstate: *mut fmi2FMUstate
                ) -> fmi2Status;

                fmi2GetDirectionalDerivative => get_directional_derivative(
                    c: fmi2Component,
                    vUnknown_ref: *const fmi2ValueReference,
                    nUnknown: usize,
                    vKnown_ref: *const fmi2ValueReference,
                    nKnown: usize,
                    dvKnown: *const fmi2Real,
                    dvUnknown: *mut fmi2Real
                ) -> fmi2Status;
                fmi2SetRealInputDerivatives => set_real_input_derivatives(
                    c: fmi2Component,
                    vr: *const fmi2ValueReference,
                    nvr: usize,
                    order: *const fmi2Integer,
                    value: *const fmi2Real
                ) -> fmi2Status;
                fmi2GetRealOutputDerivatives => get_real_output_derivatives(
                    c: fmi2Component,
                    vr: *const fmi2ValueReference,
                    nvr: usize,
                    order: *const fmi2Integer,
                    value: *mut fmi2Real
                ) -> fmi2Status;

                fmi2DoStep => do_step(
                    c: fmi2Component,
                    currentCommunicationPoint: fmi2Real,
                    communicationStepSize: fmi2Real,
                    noSetFMUStatePriorToCurrentPoint: fmi2Boolean
                ) -> fmi2Status;
                fmi2CancelStep => cancel_step(c: fmi2Component) -> fmi2Status;
                fmi2GetStatus => get_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
                fmi2GetRealStatus => get_real_status(c: fmi2Component, s: fmi2StatusKind,
                    value: *mut fmi2Real) -> fmi2Status;
                fmi2GetIntegerStatus => get_integer_status(c: fmi2Component, s: fmi2StatusKind,
                    value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBooleanStatus => get_boolean_status(c: fmi2Component, s: fmi2StatusKind,
                    value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetStringStatus => get_string_status(c: fmi2Component, s: fmi2StatusKind,
                    value: *mut fmi2String) -> fmi2Status;
            }
        };
    };
}

/// The model-specific `extern "C"` functions of [`export_fmu!`]: for each
/// entry `fmi2X => body(params) -> result;` a `#[no_mangle]` function
/// `fmi2X(params) -> result` that calls `fmi_layer::abi::body::<Model>` with
/// its parameters. Not for direct use.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2_functions {
    ($model:ty; $($c_name:ident => $body:ident($($arg:ident: $arg_ty:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
        $(
            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn $c_name($($arg: $arg_ty),*) $(-> $ret)? {
                unsafe { $crate::abi::$body::<$model>($($arg),*) }
            }
        )*
    };
}
