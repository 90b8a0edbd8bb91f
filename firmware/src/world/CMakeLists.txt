wbl_firmware_component(world DEPS core kinematics kmp)
