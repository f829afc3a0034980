//! DhtDriveCycle.fmu binary: the FMI 2.0 Co-Simulation C ABI of
//! [`dht_cycle::DhtDriveCycle`], emitted by `dht_fmi::export_fmu!`. The only
//! `unsafe` code is inside the macro's wrappers (allowed there locally).
#![deny(unsafe_code)]

dht_fmi::export_fmu!(dht_cycle::DhtDriveCycle);
