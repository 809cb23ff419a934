foreach(unit time_optimal time_fixed sync_optimal sync_options position_range online filtered property alloc batch_csv)
  mla_add_test(NAME otg_${unit}_test SOURCES ${unit}_test.cpp LIBS mla::otg mla::core LABEL otg)
endforeach()
