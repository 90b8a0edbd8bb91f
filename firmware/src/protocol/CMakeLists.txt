wbl_firmware_component(protocol DEPS core kinematics)
