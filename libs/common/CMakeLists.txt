# What every library shares, below geometry: the always-on check (check.h) and the annotated
# mutexes (mutex.h).
designate_library(designate_common
  SOURCES check.cc
  PUBLIC_DEPS absl::base)
