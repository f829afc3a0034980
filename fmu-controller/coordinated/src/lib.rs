//! DhtCoordinatedController.fmu binary: the FMI 2.0 and FMI 3.0 Co-Simulation C ABIs of
//! [`fmu_controller::CoordinatedController`], emitted by
//! `fmi_layer::export_fmu!` and `fmi_layer::export_fmu3!`. The only `unsafe` code is inside the macros'
//! wrappers (allowed there locally).
#![deny(unsafe_code)]

fmi_layer::export_fmu!(fmu_controller::CoordinatedController);
fmi_layer::export_fmu3!(fmu_controller::CoordinatedController);
