/* The option tables of the core's own sections: [study], [active]; [design] is built from the
 * plugins' design variables. Internal to libtentacle. */
#ifndef TENTACLE_RUNTIME_TABLES_H
#define TENTACLE_RUNTIME_TABLES_H

#include <tentacle/host/runtime.h>

typedef struct tn_design_state {
    tn_dlist bounds[TN_MAX_DIM];
    char def[TN_MAX_DIM][80];
} tn_design_state;

extern const tn_option tn_study_table[];
extern const tn_option tn_active_table[];

#endif
