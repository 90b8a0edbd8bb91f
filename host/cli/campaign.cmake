# `wbl campaign` (cmd_campaign.cpp): the scenario generator and campaign runner of host/campaign.
target_link_libraries(wbl PRIVATE wbl::campaign)
