/* Progress of a long loop on stderr: a bar redrawn in place on a terminal, a line every few
 * seconds elsewhere. Internal to libtentacle-host (the evaluator draws it). */
#ifndef TENTACLE_CORE_PROGRESS_H
#define TENTACLE_CORE_PROGRESS_H

typedef struct tn_progress tn_progress;

/* A progress display of total steps under label; when enabled is 0 it draws nothing. NULL when
 * out of memory (the other functions accept NULL). */
tn_progress *tn_progress_new(const char *label, long total, int enabled);

/* Redraws with done steps so far, failed of them (at most every 0.2 s on a terminal, 5 s
 * elsewhere). */
void tn_progress_update(tn_progress *p, long done, long failed);

/* Draws the final state (on a terminal, or when the loop took over a second) and frees p. */
void tn_progress_finish(tn_progress *p, long done, long failed);

#endif
