# -DGRANFLOW_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer for every target.
# The test suite passes under it (see README, "Sanitizer build").
if(GRANFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
