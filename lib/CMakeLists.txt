# Dependencies point one way: geometry <- io, sim, detection <- solvers <- evaluation <- report <- tools
foreach(layer geometry io detection sim solvers evaluation report)
  add_subdirectory(${layer})
endforeach()
