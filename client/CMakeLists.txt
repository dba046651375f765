# The geotraj command-line client, one folder a role and one library target a folder. A folder
# may use only the folders below it (checked on every build by cmake/check_layers.cmake):
#
#   cli/         command-line plumbing every command shares: the database and the service link,
#                time arguments, settings files, output files, the progress bar
#   trajectory/  stored trajectories: reading, interpolation, body motion, exterior
#                orientation, epoch selection, comparison with a truth          (uses cli)
#   formats/     files read and written: KF-GINS text, truth .nav, CSV, SBET/smrmsg,
#                GeoJSON/KML, event files, LCM logs                             (uses trajectory, cli)
#   report/      what a user reads about a solution: the adjustment summary, the HTML/SVG
#                report, display units                                          (uses formats, trajectory, cli)
#   commands/    one cmd_NAME.cpp per subcommand, the command list, main: the `geotraj`
#                executable                                                     (uses all of the above, service/sim)
add_subdirectory(cli)
add_subdirectory(trajectory)
add_subdirectory(formats)
add_subdirectory(report)
add_subdirectory(commands)
