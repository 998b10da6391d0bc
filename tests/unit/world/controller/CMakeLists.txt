# Added from services/controller/CMakeLists.txt (the pure controller core,
# closed through the pure world of sim/world: no DDS, no processes).
visform_test(test_controller_core SOURCES test_controller_core.cpp
             DEPS visform::controller_core visform::world)
