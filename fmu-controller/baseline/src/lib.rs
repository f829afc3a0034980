//! DhtBaselineController.fmu binary: the FMI 2.0 and FMI 3.0 Co-Simulation C ABIs of
//! [`dht_controller::BaselineController`], emitted by
//! `dht_fmi::export_fmu!` and `dht_fmi::export_fmu3!`. The only `unsafe` code is inside the macros'
//! wrappers (allowed there locally).
#![deny(unsafe_code)]

dht_fmi::export_fmu!(dht_controller::BaselineController);
dht_fmi::export_fmu3!(dht_controller::BaselineController);
