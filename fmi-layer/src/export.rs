//! `export_fmu!`: the 34 `extern "C"` functions of FMI 2.0 Co-Simulation
//! for one model type.

/// Emit the 34 `fmi2*` functions of the FMI 2.0 Co-Simulation interface
/// for a model type implementing [`FmuModel`](crate::FmuModel). Invoke it
/// once, at the root of a `cdylib` crate:
///
/// ```ignore
/// dht_fmi::export_fmu!(dht_plant::DhtPlant);
/// ```
///
/// Each function is a one-line wrapper around the generic body in
/// [`dht_fmi::abi`](crate::abi); the model crate itself needs no `unsafe`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use $crate::ffi::{
                fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String,
                fmi2Type, fmi2ValueReference,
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

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) -> fmi2Status {
                unsafe { $crate::abi::set_debug_logging::<$model>(c, loggingOn, nCategories, categories) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { $crate::abi::instantiate::<$model>(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, visible, loggingOn) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { $crate::abi::free_instance::<$model>(c) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::abi::setup_experiment::<$model>(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::abi::enter_initialization_mode::<$model>(c) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::abi::exit_initialization_mode::<$model>(c) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::abi::terminate::<$model>(c) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::abi::reset::<$model>(c) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
                unsafe { $crate::abi::get_real::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
                unsafe { $crate::abi::get_integer::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status {
                unsafe { $crate::abi::get_boolean::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
                unsafe { $crate::abi::get_string::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
                unsafe { $crate::abi::set_real::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
                unsafe { $crate::abi::set_integer::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status {
                unsafe { $crate::abi::set_boolean::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
                unsafe { $crate::abi::set_string::<$model>(c, vr, nvr, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::abi::get_fmu_state::<$model>(c, FMUstate) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::abi::set_fmu_state::<$model>(c, FMUstate) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { $crate::abi::free_fmu_state::<$model>(c, FMUstate) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                unsafe { $crate::abi::serialized_fmu_state_size::<$model>(c, FMUstate, size) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) -> fmi2Status {
                unsafe { $crate::abi::serialize_fmu_state::<$model>(c, FMUstate, serializedState, size) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { $crate::abi::de_serialize_fmu_state::<$model>(c, serializedState, size, FMUstate) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                vUnknown_ref: *const fmi2ValueReference,
                nUnknown: usize,
                vKnown_ref: *const fmi2ValueReference,
                nKnown: usize,
                dvKnown: *const fmi2Real,
                dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::abi::get_directional_derivative::<$model>(c, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::abi::set_real_input_derivatives::<$model>(c, vr, nvr, order, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { $crate::abi::get_real_output_derivatives::<$model>(c, vr, nvr, order, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { $crate::abi::do_step::<$model>(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { $crate::abi::cancel_step::<$model>(c) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
                unsafe { $crate::abi::get_status::<$model>(c, s, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                unsafe { $crate::abi::get_real_status::<$model>(c, s, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
                unsafe { $crate::abi::get_integer_status::<$model>(c, s, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
                unsafe { $crate::abi::get_boolean_status::<$model>(c, s, value) }
            }

            #[no_mangle]
            #[allow(non_snake_case, unsafe_code, clippy::not_unsafe_ptr_arg_deref)]
            pub extern "C" fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
                unsafe { $crate::abi::get_string_status::<$model>(c, s, value) }
            }
        };
    };
}
