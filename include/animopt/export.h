// ANIMOPT_API marks the library's API: the functions and classes of include/animopt/.
// The shared libanimopt (BUILD_SHARED_LIBS=ON) is compiled with -fvisibility=hidden
// and ANIMOPT_SHARED defined, so that only these names are exported; its users get
// ANIMOPT_SHARED from the CMake target and from pkg-config. The static library
// defines nothing: ANIMOPT_API is empty and the names keep the compiler's default.
#pragma once

#if defined(ANIMOPT_SHARED) && (defined(__GNUC__) || defined(__clang__))
#define ANIMOPT_API __attribute__((visibility("default")))
#else
#define ANIMOPT_API
#endif
