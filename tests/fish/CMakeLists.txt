auvplan_add_test_suite(test_fish
  SOURCES
    RingTest.cpp
    SchoolTest.cpp
  LIBS auvplan_fish)
