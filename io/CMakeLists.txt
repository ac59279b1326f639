# rac_io: devices and protocols, depends on rt/core only. One target per concern, gathered
# into rac_io. rac_sim (io/sim) is the simulated cell and is not part of rac_io.
add_library(rac_io INTERFACE)
target_link_libraries(rac_io INTERFACE rac_rt_core)
add_subdirectory(jr3)      # rac_io_jr3, jr3sim
add_subdirectory(val)      # rac_io_val, valsim
add_subdirectory(console)  # rac_io_console, rac-console
add_subdirectory(sim)      # rac_sim, cellsim
foreach(part rac_io_jr3 rac_io_val rac_io_console)
  if(TARGET ${part})
    target_link_libraries(rac_io INTERFACE ${part})
  endif()
endforeach()
