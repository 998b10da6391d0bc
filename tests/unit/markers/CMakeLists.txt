visform_test(test_markers
  SOURCES test_codebook.cpp test_octagon_geometry.cpp test_face_image.cpp
  DEPS visform::markers)
