fmi2_export::export_fmu!(fmu_controller::fmu::ControllerFmu);
fmi3_export::export_fmu3!(fmu_controller::fmu::ControllerFmu);
