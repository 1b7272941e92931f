# Ziebart et al. (2008) maximum-entropy IRL (orbcatch/irl/maxent.py): backward pass (partition functions),
# forward pass (state visitation D), gradient f_tilde - D . phi; gamma is the evaluation planner's discount
family: orbcatch.irl.spec.SPEC
name: maxent
gamma: 0.99
lr: 0.1            # gradient-ascent step on theta
iterations: 200
horizon: 100       # T states; longer than the demonstrations pads them with their absorbing terminal
causal: false      # false: the 2008 paper's backup log E[Z]; true: causal entropy (Ziebart 2010) E[log Z], as imitation's MCE IRL
