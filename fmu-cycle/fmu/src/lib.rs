//! DhtDriveCycle.fmu binary: the FMI 2.0 and FMI 3.0 Co-Simulation C ABIs of
//! [`fmu_cycle::DhtDriveCycle`], emitted by `fmi_layer::export_fmu!` and `fmi_layer::export_fmu3!`. The only
//! `unsafe` code is inside the macro's wrappers (allowed there locally).
#![deny(unsafe_code)]

fmi_layer::export_fmu!(fmu_cycle::DhtDriveCycle);
fmi_layer::export_fmu3!(fmu_cycle::DhtDriveCycle);
