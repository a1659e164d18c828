# One library per layer, linked only downwards (ARCHITECTURE.md): a wrong-way include fails to link.
add_library(rds_core core/pose.cpp core/input_text.cpp)
target_include_directories(rds_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rds_core PUBLIC Eigen3::Eigen)

add_library(rds_model model/json_reader.cpp model/load_model.cpp model/validate_inertia.cpp
            model/validate_model.cpp)
target_link_libraries(rds_model PUBLIC rds_core PRIVATE nlohmann_json::nlohmann_json)

add_library(rds_kinematics kinematics/forward_kinematics.cpp kinematics/jacobian.cpp
            kinematics/spherical_wrist_ik.cpp kinematics/numeric_ik.cpp kinematics/inverse_kinematics.cpp)
target_link_libraries(rds_kinematics PUBLIC rds_model)

add_library(rds_dynamics dynamics/dynamics_data.cpp dynamics/rnea.cpp dynamics/crba.cpp dynamics/aba.cpp
            dynamics/drive_terms.cpp dynamics/energy.cpp dynamics/newton_euler.cpp dynamics/state_check.cpp
            dynamics/ode_dynamics.cpp dynamics/backend.cpp)
target_link_libraries(rds_dynamics PUBLIC rds_kinematics PRIVATE PkgConfig::ODE)

add_library(rds_control control/design.cpp control/cascade.cpp control/closed_loop.cpp)
target_link_libraries(rds_control PUBLIC rds_dynamics)

# rcs (the interpolator) needs only the kinematics: it plans commands, it does not know dynamics or control.
add_library(rds_rcs rcs/profile.cpp rcs/profile_between.cpp rcs/ptp.cpp rcs/lin.cpp rcs/cartesian_sampler.cpp
                    rcs/planned_motion.cpp rcs/blend.cpp rcs/interpolator.cpp rcs/validate_motion.cpp rcs/program_json.cpp
                    rcs/fine_interpolation.cpp rcs/messages.cpp rcs/lookahead.cpp rcs/lookahead_chain.cpp rcs/lookahead_chain_add.cpp rcs/path_curve.cpp rcs/blend_curve.cpp)
target_link_libraries(rds_rcs PUBLIC rds_kinematics PRIVATE nlohmann_json::nlohmann_json)

# session: one virtual controller = interpolator + cascade + dynamics (the RRS services' core).
add_library(rds_session session/session.cpp session/session_settings.cpp session/session_machine.cpp
                        session/path_player.cpp session/timing.cpp session/run_trace.cpp
                        session/program_runner.cpp)
target_link_libraries(rds_session PUBLIC rds_rcs rds_control)
