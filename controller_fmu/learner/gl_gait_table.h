/* Gait-table learning (paper section III-B) and blind random search.
 *
 * A module owns `actuators` columns of a gait table with `rows` rows.  Each
 * entry (row, actuator) is an independent learning process (gl_learner) that
 * picks one set-point out of `n_setpoints`.  During an iteration of length T,
 * row r is active for t/T in [r/rows, (r+1)/rows), and actuator k is driven
 * to pose[k] + setpoint[choice(r, k)].  All processes of all modules learn
 * in parallel from the one shared reward.
 *
 * Blind random search (GL_STRATEGY_BLIND_SEARCH), the paper's second
 * baseline, over whole tables:
 *   - iteration 0 plays a random table: every entry of every module takes a
 *     uniformly random set-point;
 *   - when iteration k played a random table and its reward R beats the best
 *     reward seen so far (or none was seen), that table becomes the best;
 *   - iteration k+1 plays a fresh random table with probability epsilon,
 *     otherwise the best table.
 * The explore-or-exploit choice must be the same on every module, so it
 * comes from a hash of (team_seed, iteration) that all modules share rather
 * than from a message.  The best table is never re-evaluated: a lucky noisy
 * sample stays best, as in the classic method. */
#ifndef GL_GAIT_TABLE_H
#define GL_GAIT_TABLE_H

#include "gl_learner.h"

typedef struct {
    gl_learner_config learner; /* n_actions = number of set-points */
    uint8_t actuators;         /* 1..GL_MAX_ACTUATORS */
    uint8_t rows;              /* 1..GL_MAX_ROWS */
    gl_real setpoint[GL_MAX_ACTIONS];   /* rad */
    gl_real pose[GL_MAX_ACTUATORS];     /* rad, actuation is relative to it */
    uint32_t team_seed;        /* shared by all modules; blind search only */
} gl_table_config;

typedef struct {
    gl_learner entry[GL_MAX_ENTRIES]; /* index row * actuators + actuator */
    uint8_t best[GL_MAX_ENTRIES];     /* blind search: best table's choices */
    gl_real best_reward;
    uint8_t has_best;
    uint8_t exploring;                /* blind search: current table is random */
} gl_gait_table;

int  gl_table_config_check(const gl_table_config *cfg, const char **field);
bool gl_table_config_equal(const gl_table_config *a, const gl_table_config *b);
/* Checks a table's state (e.g. restored from a saved copy) under cfg:
 * every used entry's learner, the best table's choices and the flags.
 * 0, or -1 with the fault in *what. */
int  gl_table_state_check(const gl_gait_table *t, const gl_table_config *cfg, const char **what);
void gl_table_init(gl_gait_table *t, const gl_table_config *cfg,
                   uint32_t seed, uint32_t module_id);
/* Reward for the iteration just played; `next_iteration` numbers the one
 * about to start (blind search uses it for the shared decision). */
void gl_table_reward(gl_gait_table *t, const gl_table_config *cfg,
                     gl_real reward, int32_t next_iteration);
uint8_t gl_table_choice(const gl_gait_table *t, const gl_table_config *cfg,
                        uint8_t row, uint8_t actuator);
/* Row active at `phase` in [0, 1]. */
uint8_t gl_table_row(const gl_table_config *cfg, gl_real phase);
/* Target angle of `actuator` at `phase` of the iteration, in rad. */
gl_real gl_table_target(const gl_gait_table *t, const gl_table_config *cfg,
                        uint8_t actuator, gl_real phase);

#endif
