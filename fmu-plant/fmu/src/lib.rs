// DhtPlant.fmu cdylib: dht_fmi::export_fmu!(dht_plant::DhtPlant);
