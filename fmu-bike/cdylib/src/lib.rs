fmi2_export::export_fmu!(fmu_bike::fmu::BikeFmu);
fmi3_export::export_fmu3!(fmu_bike::fmu::BikeFmu);
