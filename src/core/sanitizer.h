#pragma once
// AFTERGLOW_ASAN is 1 in AddressSanitizer builds (GCC and Clang), where a few things run
// differently: see its uses.
#if defined(__SANITIZE_ADDRESS__)
#define AFTERGLOW_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AFTERGLOW_ASAN 1
#endif
#endif
#ifndef AFTERGLOW_ASAN
#define AFTERGLOW_ASAN 0
#endif
