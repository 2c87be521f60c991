/* Drives FMU instances through whole lifecycles for valgrind: usage
 *   lifecycle LIBRARY CYCLES GUID:STEP:VR,VR,... [GUID:STEP:VR,...]...
 * Each cycle takes the next model spec in turn: instantiate, set up, initialise, three steps,
 * read the given Real value references, save / serialise / restore the FMU state, one rejected
 * call, terminate, reset, free; and one instantiation with a wrong GUID. Exit status 0 when
 * every call returned what it should. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Boolean;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static size_t logged;

static void logger(void *env, const char *name, fmi2Status status, const char *category, const char *format, ...) {
    char buffer[2048];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    logged += strlen(buffer) + strlen(name) + strlen(category) + (size_t)status + (env != NULL);
}

#define LOAD(name) name##_t name = (name##_t)dlsym(library, #name); if (!name) { fprintf(stderr, "no %s\n", #name); return 2; }
typedef fmi2Component (*fmi2Instantiate_t)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*fmi2FreeInstance_t)(fmi2Component);
typedef fmi2Status (*fmi2SetDebugLogging_t)(fmi2Component, fmi2Boolean, size_t, const char *const[]);
typedef fmi2Status (*fmi2SetupExperiment_t)(fmi2Component, fmi2Boolean, double, double, fmi2Boolean, double);
typedef fmi2Status (*fmi2EnterInitializationMode_t)(fmi2Component);
typedef fmi2Status (*fmi2ExitInitializationMode_t)(fmi2Component);
typedef fmi2Status (*fmi2Terminate_t)(fmi2Component);
typedef fmi2Status (*fmi2Reset_t)(fmi2Component);
typedef fmi2Status (*fmi2GetReal_t)(fmi2Component, const fmi2ValueReference[], size_t, double[]);
typedef fmi2Status (*fmi2DoStep_t)(fmi2Component, double, double, fmi2Boolean);
typedef fmi2Status (*fmi2GetFMUstate_t)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*fmi2SetFMUstate_t)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*fmi2FreeFMUstate_t)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*fmi2SerializedFMUstateSize_t)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*fmi2SerializeFMUstate_t)(fmi2Component, fmi2FMUstate, char[], size_t);
typedef fmi2Status (*fmi2DeSerializeFMUstate_t)(fmi2Component, const char[], size_t, fmi2FMUstate *);

#define EXPECT(call, status) do { if ((call) != (status)) { fprintf(stderr, "cycle %d: %s did not return %s\n", cycle, #call, #status); return 1; } } while (0)

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: lifecycle LIBRARY CYCLES GUID:STEP:VR,... ...\n");
        return 2;
    }
    void *library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetDebugLogging) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2Terminate) LOAD(fmi2Reset)
    LOAD(fmi2GetReal) LOAD(fmi2DoStep) LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate) LOAD(fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate) LOAD(fmi2DeSerializeFMUstate)

    fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    const char *all[] = {"logAll"};
    int cycles = atoi(argv[2]), models = argc - 3;
    for (int cycle = 0; cycle < cycles; cycle++) {
        char spec[4096];
        strncpy(spec, argv[3 + cycle % models], sizeof spec - 1);
        spec[sizeof spec - 1] = 0;
        char *guid = strtok(spec, ":"), *step_text = strtok(NULL, ":"), *vr_text = strtok(NULL, ":");
        double step = atof(step_text), values[64];
        fmi2ValueReference vrs[64];
        size_t n = 0;
        for (char *vr = strtok(vr_text, ","); vr && n < 64; vr = strtok(NULL, ",")) vrs[n++] = (fmi2ValueReference)atoi(vr);

        if (fmi2Instantiate("wrong", 1, "{00000000-0000-0000-0000-000000000000}", "file:///tmp", &callbacks, 0, 1) != NULL) {
            fprintf(stderr, "cycle %d: a wrong GUID was instantiated\n", cycle);
            return 1;
        }
        fmi2Component c = fmi2Instantiate("lifecycle", 1, guid, "file:///tmp", &callbacks, 0, cycle % 2);
        if (!c) { fprintf(stderr, "cycle %d: instantiation failed\n", cycle); return 1; }
        EXPECT(fmi2SetDebugLogging(c, 1, 1, all), fmi2OK);
        EXPECT(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), fmi2OK);
        EXPECT(fmi2EnterInitializationMode(c), fmi2OK);
        EXPECT(fmi2GetReal(c, vrs, n, values), fmi2OK);
        EXPECT(fmi2ExitInitializationMode(c), fmi2OK);
        double t = 0.0;
        for (int k = 0; k < 3; k++, t += step) EXPECT(fmi2DoStep(c, t, step, 0), fmi2OK);
        EXPECT(fmi2GetReal(c, vrs, n, values), fmi2OK);
        fmi2FMUstate state = NULL, restored = NULL;
        size_t size = 0;
        EXPECT(fmi2GetFMUstate(c, &state), fmi2OK);
        EXPECT(fmi2SerializedFMUstateSize(c, state, &size), fmi2OK);
        char *bytes = malloc(size);
        EXPECT(fmi2SerializeFMUstate(c, state, bytes, size), fmi2OK);
        EXPECT(fmi2DeSerializeFMUstate(c, bytes, size, &restored), fmi2OK);
        bytes[size / 2] ^= 1;
        EXPECT(fmi2DeSerializeFMUstate(c, bytes, size, &restored), fmi2Error);
        free(bytes);
        /* The corrupt state was rejected: the instance is in the Error state, nothing continues */
        EXPECT(fmi2DoStep(c, t, step, 0), fmi2Error);
        /* until a state from before the error is set. */
        EXPECT(fmi2SetFMUstate(c, restored), fmi2OK);
        EXPECT(fmi2DoStep(c, t, step, 0), fmi2OK);
        EXPECT(fmi2DoStep(c, t + 1.0, step, 0), fmi2Error);
        EXPECT(fmi2Terminate(c), fmi2Error);
        EXPECT(fmi2SetFMUstate(c, state), fmi2OK);
        EXPECT(fmi2Terminate(c), fmi2OK);
        EXPECT(fmi2FreeFMUstate(c, &state), fmi2OK);
        EXPECT(fmi2FreeFMUstate(c, &restored), fmi2OK);
        EXPECT(fmi2DoStep(c, t + step, step, 0), fmi2Error);
        EXPECT(fmi2Reset(c), fmi2OK);
        fmi2FreeInstance(c);
    }
    printf("%d cycles, %zu bytes of log\n", cycles, logged);
    return 0;
}
