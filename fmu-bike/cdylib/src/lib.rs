fmi2_export::export_fmu!(fmu_bike::fmu::BikeFmu);
