"""A Python controller callback closes the paper's loop (the LQG servo of `flexrobot paper` on the
ζ_L = 0 rig) exactly as the study's Rust closure does (reference: flexrobot's own run of Experiment 1,
PaperServo.experiment, the code behind `flexrobot paper`'s exp1.csv), to 1e-12."""

import flexrobot
from conftest import ROBOTS, assert_close

T_END = 0.5  # s: 100 samples, the step response's rise


def test_a_python_callback_reproduces_the_rust_loop():
    robot = flexrobot.load(ROBOTS / "paper_rig_roll0.urdf")
    servo = flexrobot.PaperServo(robot)
    reference = servo.experiment(robot, t_end=T_END)
    servo.reset()
    samples = []

    def law(t, q, qd):
        u = servo.step([servo.reference], servo.measure(q))
        samples.append(t)
        return u

    tr = robot.simulate(
        T_END,
        voltage={servo.joint: 0.0},
        gravity=False,
        method="dop853",
        rtol=1e-10,
        atol=1e-12,
        dt_out=servo.output_interval,
        controller=law,
        controlled=[servo.joint],
        sample_time=servo.sample_time,
    )
    assert len(samples) >= round(T_END / servo.sample_time), "called at the sample rate"
    assert_close(tr["t"], reference["t"], what="t")
    assert_close(tr[f"q:{servo.joint}"], reference["theta_b"], what="theta_b")
    assert_close(tr["beam.w1"], reference["q1"], what="q1")
    assert_close(tr["beam.w2"], reference["q2"], what="q2")
    assert_close(tr[f"i:{servo.joint}"], reference["i"], what="i")
