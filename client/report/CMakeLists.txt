# What a user reads about a solution: the summary of `geotraj adjust` (text, JSON), sensor
# errors in display units, accuracy statistics of the stored std, and the self-contained
# HTML report of `geotraj report` with its SVG plots and thinned series.
# May use: client/formats, client/trajectory, client/cli, storage, service/nav, service/adjust.
add_library(geotraj_client_report
    adjust_report.cpp
    display_units.cpp
    input_figures.cpp
    html_report.cpp
    report_data.cpp
    series_thinning.cpp
    std_statistics.cpp
    svg_plot.cpp
)
target_include_directories(geotraj_client_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(geotraj_client_report
    PUBLIC geotraj_client_formats geotraj_client_trajectory geotraj_client_cli nlohmann_json::nlohmann_json
)
geotraj_target_settings(geotraj_client_report)
