"""Several instances in one process are independent, also stepped from different threads."""
import threading


def run(slave, name, frequency, steps=10):
    s = slave(name)
    s.initialize(scene="fast", threads=1, frequency=frequency)
    out = []
    for _ in range(steps):
        s.step(0.02)
        out.append(s.outputs())
    return s, out


def test_two_instances_stepped_in_turn_give_the_results_each_gives_alone(slave, core_ready):
    _, alone_a = run(slave, "alone-a", 4.0)
    _, alone_b = run(slave, "alone-b", 2.0)
    a = slave("a")
    b = slave("b")
    a.initialize(scene="fast", threads=1, frequency=4.0)
    b.initialize(scene="fast", threads=1, frequency=2.0)
    out_a, out_b = [], []
    for _ in range(10):
        a.step(0.02)
        b.step(0.02)
        out_a.append(a.outputs())
        out_b.append(b.outputs())
    assert out_a == alone_a
    assert out_b == alone_b
    assert out_a != out_b
    # a bad call on one leaves the other alone
    assert b.status_of(lambda: b.set(frequency=99.0)) == 2
    a.step(0.02)
    assert a.last_message() == ""


def test_instances_stepped_from_different_threads_are_independent(slave, core_ready):
    _, alone = zip(*(run(slave, f"seq-{f}", f, steps=8) for f in (1.0, 3.0, 5.0)))
    slaves = []
    for f in (1.0, 3.0, 5.0):
        s = slave(f"thr-{f}")
        s.initialize(scene="fast", threads=1, frequency=f)
        slaves.append(s)
    results = [[] for _ in slaves]
    errors = []

    def work(i):
        try:
            for _ in range(8):
                slaves[i].step(0.02)
                results[i].append(slaves[i].outputs())
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(slaves))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    for got, expected in zip(results, alone):
        assert got == expected


def test_an_instance_with_several_threads_gives_the_same_results(slave, core_ready):
    # threads = 2 explicitly: threads = 0 runs a grid as small as `fast`'s on one
    one = slave("one-thread")
    one.initialize(scene="fast", threads=1)
    two = slave("two-threads")
    two.initialize(scene="fast", threads=2)
    for _ in range(5):
        one.step(0.02)
        two.step(0.02)
    assert one.outputs() == two.outputs()
    assert one.outputs()["max_abs_u"] > 0  # the fluid moved: the equal values are not both zero
