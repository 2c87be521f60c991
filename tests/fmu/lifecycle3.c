/* The FMI 3.0 twin of lifecycle.c, for valgrind: usage
 *   lifecycle3 LIBRARY CYCLES TOKEN:STEP:VR,VR,... [TOKEN:STEP:VR,...]...
 * Each cycle takes the next model spec in turn: instantiate (event mode and early return on
 * every other cycle), initialise, three steps (through Event Mode when it is used), read the
 * given Float64 value references, save / serialise / restore the FMU state, one rejected call,
 * terminate, reset, free; and one instantiation with a wrong token. Exit status 0 when every
 * call returned what it should. */
#include <dlfcn.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef unsigned int fmi3ValueReference;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, const char *, const char *);

static size_t logged;

static void log_message(void *env, fmi3Status status, const char *category, const char *message) {
    logged += strlen(message) + strlen(category) + (size_t)status + (env != NULL);
}

#define LOAD(name) name##_t name = (name##_t)dlsym(library, #name); if (!name) { fprintf(stderr, "no %s\n", #name); return 2; }
typedef fmi3Instance (*fmi3InstantiateCoSimulation_t)(const char *, const char *, const char *, bool, bool, bool, bool,
                                                      const fmi3ValueReference[], size_t, void *, fmi3LogMessageCallback, void *);
typedef void (*fmi3FreeInstance_t)(fmi3Instance);
typedef fmi3Status (*fmi3SetDebugLogging_t)(fmi3Instance, bool, size_t, const char *const[]);
typedef fmi3Status (*fmi3EnterInitializationMode_t)(fmi3Instance, bool, double, double, bool, double);
typedef fmi3Status (*fmi3ExitInitializationMode_t)(fmi3Instance);
typedef fmi3Status (*fmi3EnterEventMode_t)(fmi3Instance);
typedef fmi3Status (*fmi3EnterStepMode_t)(fmi3Instance);
typedef fmi3Status (*fmi3UpdateDiscreteStates_t)(fmi3Instance, bool *, bool *, bool *, bool *, bool *, double *);
typedef fmi3Status (*fmi3Terminate_t)(fmi3Instance);
typedef fmi3Status (*fmi3Reset_t)(fmi3Instance);
typedef fmi3Status (*fmi3GetFloat64_t)(fmi3Instance, const fmi3ValueReference[], size_t, double[], size_t);
typedef fmi3Status (*fmi3DoStep_t)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
typedef fmi3Status (*fmi3GetFMUState_t)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*fmi3SetFMUState_t)(fmi3Instance, fmi3FMUState);
typedef fmi3Status (*fmi3FreeFMUState_t)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*fmi3SerializedFMUStateSize_t)(fmi3Instance, fmi3FMUState, size_t *);
typedef fmi3Status (*fmi3SerializeFMUState_t)(fmi3Instance, fmi3FMUState, unsigned char[], size_t);
typedef fmi3Status (*fmi3DeserializeFMUState_t)(fmi3Instance, const unsigned char[], size_t, fmi3FMUState *);

#define EXPECT(call, status) do { if ((call) != (status)) { fprintf(stderr, "cycle %d: %s did not return %s\n", cycle, #call, #status); return 1; } } while (0)

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: lifecycle3 LIBRARY CYCLES TOKEN:STEP:VR,... ...\n");
        return 2;
    }
    void *library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!library) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi3InstantiateCoSimulation) LOAD(fmi3FreeInstance) LOAD(fmi3SetDebugLogging)
    LOAD(fmi3EnterInitializationMode) LOAD(fmi3ExitInitializationMode) LOAD(fmi3EnterEventMode)
    LOAD(fmi3EnterStepMode) LOAD(fmi3UpdateDiscreteStates) LOAD(fmi3Terminate) LOAD(fmi3Reset)
    LOAD(fmi3GetFloat64) LOAD(fmi3DoStep) LOAD(fmi3GetFMUState) LOAD(fmi3SetFMUState) LOAD(fmi3FreeFMUState)
    LOAD(fmi3SerializedFMUStateSize) LOAD(fmi3SerializeFMUState) LOAD(fmi3DeserializeFMUState)

    const char *all[] = {"logAll"};
    int cycles = atoi(argv[2]), models = argc - 3;
    for (int cycle = 0; cycle < cycles; cycle++) {
        char spec[4096];
        strncpy(spec, argv[3 + cycle % models], sizeof spec - 1);
        spec[sizeof spec - 1] = 0;
        char *token = strtok(spec, ":"), *step_text = strtok(NULL, ":"), *vr_text = strtok(NULL, ":");
        double step = atof(step_text), values[64], last = 0.0, next_time = 0.0;
        fmi3ValueReference vrs[64];
        size_t n = 0;
        for (char *vr = strtok(vr_text, ","); vr && n < 64; vr = strtok(NULL, ",")) vrs[n++] = (fmi3ValueReference)atoi(vr);
        bool events = cycle % 2 == 1, event = false, terminate = false, early = false, f1, f2, f3, f4;

        if (fmi3InstantiateCoSimulation("wrong", "{00000000-0000-0000-0000-000000000000}", "/tmp/", false, true,
                                        false, false, NULL, 0, NULL, log_message, NULL) != NULL) {
            fprintf(stderr, "cycle %d: a wrong token was instantiated\n", cycle);
            return 1;
        }
        fmi3Instance c = fmi3InstantiateCoSimulation("lifecycle", token, "/tmp/", false, cycle % 3 == 0, events, events,
                                                     NULL, 0, NULL, cycle % 4 == 0 ? NULL : log_message, NULL);
        if (!c) { fprintf(stderr, "cycle %d: instantiation failed\n", cycle); return 1; }
        EXPECT(fmi3SetDebugLogging(c, true, 1, all), fmi3OK);
        EXPECT(fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 1.0), fmi3OK);
        EXPECT(fmi3GetFloat64(c, vrs, n, values, n), fmi3OK);
        EXPECT(fmi3ExitInitializationMode(c), fmi3OK);
        if (events) {
            EXPECT(fmi3UpdateDiscreteStates(c, &f1, &terminate, &f2, &f3, &f4, &next_time), fmi3OK);
            EXPECT(fmi3EnterStepMode(c), fmi3OK);
        }
        double t = 0.0;
        for (int k = 0; k < 3; k++, t += step) {
            EXPECT(fmi3DoStep(c, t, step, false, &event, &terminate, &early, &last), fmi3OK);
            if (events) {
                EXPECT(fmi3EnterEventMode(c), fmi3OK);
                EXPECT(fmi3EnterStepMode(c), fmi3OK);
            }
        }
        EXPECT(fmi3GetFloat64(c, vrs, n, values, n), fmi3OK);
        fmi3FMUState state = NULL, restored = NULL;
        size_t size = 0;
        EXPECT(fmi3GetFMUState(c, &state), fmi3OK);
        EXPECT(fmi3SerializedFMUStateSize(c, state, &size), fmi3OK);
        unsigned char *bytes = malloc(size);
        EXPECT(fmi3SerializeFMUState(c, state, bytes, size), fmi3OK);
        EXPECT(fmi3DeserializeFMUState(c, bytes, size, &restored), fmi3OK);
        bytes[size / 2] ^= 1;
        EXPECT(fmi3DeserializeFMUState(c, bytes, size, &restored), fmi3Error);
        free(bytes);
        /* The corrupt state was rejected: the instance is in the Error state, nothing continues */
        EXPECT(fmi3DoStep(c, t, step, false, &event, &terminate, &early, &last), fmi3Error);
        /* until a state from before the error is set. */
        EXPECT(fmi3SetFMUState(c, restored), fmi3OK);
        EXPECT(fmi3DoStep(c, t, step, false, &event, &terminate, &early, &last), fmi3OK);
        EXPECT(fmi3DoStep(c, t + 1.0, step, false, &event, &terminate, &early, &last), fmi3Error);
        EXPECT(fmi3Terminate(c), fmi3Error);
        EXPECT(fmi3SetFMUState(c, state), fmi3OK);
        EXPECT(fmi3Terminate(c), fmi3OK);
        EXPECT(fmi3FreeFMUState(c, &state), fmi3OK);
        EXPECT(fmi3FreeFMUState(c, &restored), fmi3OK);
        EXPECT(fmi3DoStep(c, t + step, step, false, &event, &terminate, &early, &last), fmi3Error);
        EXPECT(fmi3Reset(c), fmi3OK);
        fmi3FreeInstance(c);
    }
    printf("%d cycles, %zu bytes of log\n", cycles, logged);
    return 0;
}
