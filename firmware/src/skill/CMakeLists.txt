wbl_firmware_component(skill DEPS core control kinematics kmp model world)
