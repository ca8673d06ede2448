/*
 * The FMI 3.0 types the C masters of tests/c use (fmi3_master.c, fmi3_me_master.c), as the
 * standard's fmi3PlatformTypes.h and fmi3FunctionTypes.h declare them (no header of the
 * standard is shipped here).
 */
#ifndef AUVCMG_TESTS_FMI3_TYPES_H
#define AUVCMG_TESTS_FMI3_TYPES_H
#include <stdbool.h>
#include <stdint.h>

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef fmi3Status (*EnterInitializationModeT)(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean,
                                               fmi3Float64);
#endif
