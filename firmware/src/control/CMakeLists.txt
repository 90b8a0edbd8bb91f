wbl_firmware_component(control DEPS core kinematics dynamics hqp model world)
