# Stored trajectories as the commands use them: the engine's value type from stored rows, the
# trajectory read around given instants, interpolation between epochs, body motion, exterior
# orientation of a mounted sensor, map frames (PROJ), epoch selection for exports, accuracy
# against a truth.
# May use: client/cli, storage, service/nav, service/adjust (result types), PROJ.
add_library(geotraj_client_trajectory
    body_motion.cpp
    epoch_selection.cpp
    exterior_orientation.cpp
    map_frame.cpp
    stored_trajectory.cpp
    trajectory_interpolation.cpp
    trajectory_reader.cpp
    truth_comparison.cpp
)
target_include_directories(geotraj_client_trajectory PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_client_trajectory PUBLIC geotraj_client_cli geotraj_adjust geotraj_nav geotraj_storage PRIVATE PROJ::proj)
geotraj_target_settings(geotraj_client_trajectory)
