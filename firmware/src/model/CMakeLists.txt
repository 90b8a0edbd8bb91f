wbl_firmware_component(model DEPS core kinematics)
