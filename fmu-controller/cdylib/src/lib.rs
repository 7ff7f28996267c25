fmi2_export::export_fmu!(fmu_controller::fmu::ControllerFmu);
