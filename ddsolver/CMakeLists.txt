# grainlab::ddsolver: data-driven solvers over material data sets.
#   core/        Mandel notation, the metric, data points, history parametrizations, error
#                norms, the fixed-point iteration shared by both continua, load stepping
#   cauchy/      the Cauchy continuum: search coordinates, assigner, solver, material-point driver
#   micropolar/  the micropolar continuum: states, metrics, assigners, history, elasticity, solver
#   synthetic/   synthetic material data sets for tests and benchmarks
file(GLOB GRAINLAB_DDSOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cauchy/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/micropolar/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/synthetic/*.cpp)
add_library(grainlab_ddsolver ${GRAINLAB_DDSOLVER_SOURCES})
add_library(grainlab::ddsolver ALIAS grainlab_ddsolver)
set_target_properties(grainlab_ddsolver PROPERTIES EXPORT_NAME ddsolver POSITION_INDEPENDENT_CODE ON LINKER_LANGUAGE CXX)
target_link_libraries(grainlab_ddsolver PUBLIC grainlab::search grainlab::fem grainlab::io grainlab::common PRIVATE OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
grainlab_target_defaults(grainlab_ddsolver)
install(TARGETS grainlab_ddsolver EXPORT grainlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainlab/ddsolver
        FILES_MATCHING PATTERN "*.hpp")
