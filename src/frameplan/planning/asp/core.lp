% frameplan's core theory of states: the derived predicates and inertia.
% The Python mirror is planning/semantics.py; keep both in step.
% holds(F,T): fluent F at time T; derived(F,T): derived atom; static(F): class fact.

#program state(t).
time(t).
% near(robot, X): at X, holding X, following or guiding person X (who goes along), near
% what holds X (through containers that are not closed, supports and persons' hands), or
% standing in room X
derived(near("robot",X),t) :- holds(at("robot",X),t).
derived(near("robot",X),t) :- holds(grasping("robot",X),t).
derived(near("robot",X),t) :- holds(following("robot",X),t).
derived(near("robot",X),t) :- derived(near("robot",Y),t), holds(in(X,Y),t),
                               not holds(closed(Y),t), not static(room(Y)).
derived(near("robot",X),t) :- derived(near("robot",Y),t), holds(on(X,Y),t),
                               not static(room(Y)).
derived(near("robot",X),t) :- derived(near("robot",P),t), holds(has(P,X),t).
located(Z,R,t) :- holds(in(Z,R),t), static(room(R)).
located(Z,R,t) :- holds(in(Z,W),t), located(W,R,t).
located(Z,R,t) :- holds(on(Z,W),t), located(W,R,t).
derived(near("robot",R),t) :- holds(at("robot",Z),t), located(Z,R,t).
% reachable(X): not shut inside a closed container, at any depth
enclosed(X,t) :- holds(in(X,Y),t), holds(closed(Y),t).
enclosed(X,t) :- holds(in(X,Y),t), enclosed(Y,t).
enclosed(X,t) :- holds(on(X,Y),t), enclosed(Y,t).
derived(reachable(X),t) :- entity(X), not enclosed(X,t).
% cleared(X): nothing is in or on X (for the places a goal or an action asks about:
% clearable/1, given by the program)
holding_some(Y,t) :- clearable(Y), holds(in(X,Y),t).
holding_some(Y,t) :- clearable(Y), holds(on(X,Y),t).
derived(cleared(X),t) :- clearable(X), not holding_some(X,t).

#program step(t).
% a sequential plan: exactly one primitive action per step, at the steps switched on
% (steps are grounded ahead of the horizon being solved and stay off until then)
#external active(t).
1 { occ(A,t) : action(A) } 1 :- active(t).
% effects win over deletes (delete, then add, as in PDDL); other fluents persist
holds(F,t) :- add(F,t).
holds(F,t) :- holds(F,t-1), not del(F,t).
% no action puts a thing in or on itself, or attaches it to itself (the simulator
% refuses such a step too; a world built from a script that merged two instances may
% start so)
:- add(in(X,X),t).
:- add(on(X,X),t).
:- add(attached(X,X),t).
