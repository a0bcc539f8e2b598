# Progress of the trainer node, published (latched) after every ES generation and every
# compensator episode, and once more when training ends.
Header header
string phase           # es0, sac1, es1, ... (empty before the first phase runs)
string module          # "cpg" or "compensator"
int32 round            # adversarial round of the phase (0 for es0)
int64 episode          # training episodes done so far (resumed runs count the earlier ones)
int64 episodes_total   # training episodes the schedule plans
float64 score          # ES: best fitness of the generation; compensator: the episode's mean reward
float64 speed_mps      # of that episode: mean speed towards the target
float64 energy_j       # of that episode: servo energy
float64 elapsed_s      # training wall-clock so far (earlier runs included)
float64 eta_s          # estimated wall-clock left
string backend         # "inproc" or "graph"
string state           # "running", "returning" (real fish swimming back to the start), "waiting_for_operator"
                       # (real fish: call trainer/next_episode), "done", "stopped" or "error"
string message         # "error": why the training failed; "waiting_for_operator": where to place the fish; else empty
