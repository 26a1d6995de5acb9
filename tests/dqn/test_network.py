import pytest
import torch

from pixelreach.dqn import QNetwork


@pytest.mark.parametrize("size, features", [(64, 800), (32, 32), (128, 5408)])
def test_flatten_size_is_computed_for_any_input(size, features):
    net = QNetwork((3, size, size), 4)
    assert net.feature_size == features
    assert net.head.in_features == features
    q, hidden = net(torch.rand(2, 3, size, size))
    assert q.shape == (2, 4) and hidden is None


def test_lstm_head_shapes():
    net = QNetwork((3, 64, 64), 6, use_lstm=True, lstm_size=32)
    assert net.lstm.input_size == 800 and net.lstm.hidden_size == 32
    assert net.head.in_features == 32
    q, (h, c) = net(torch.rand(3, 3, 64, 64))
    assert q.shape == (3, 6) and h.shape == c.shape == (3, 32)
    q2, (h2, _) = net(torch.rand(3, 3, 64, 64), (h, c))
    assert not torch.equal(h2, h)


def test_too_small_input_is_a_clear_error():
    with pytest.raises(ValueError, match="too small"):
        QNetwork((3, 16, 16), 2)


def test_construction_leaves_batchnorm_stats_alone_and_is_in_train_mode():
    net = QNetwork((3, 64, 64), 2)
    assert net.training
    for bn in (net.trunk.bn1, net.trunk.bn2, net.trunk.bn3):
        assert int(bn.num_batches_tracked) == 0
        assert torch.count_nonzero(bn.running_mean) == 0


def test_head_and_lstm_are_registered_parameters():
    """The original built them lazily in forward(), after the optimizer."""
    net = QNetwork((3, 64, 64), 2, use_lstm=True)
    names = {name for name, _ in net.named_parameters()}
    assert {"head.weight", "head.bias", "lstm.weight_ih", "lstm.weight_hh"} <= names


def test_sequence_padding_does_not_leak_into_the_first_real_step():
    torch.manual_seed(0)
    net = QNetwork((3, 32, 32), 3, use_lstm=True, lstm_size=8).eval()
    x = torch.rand(1, 4, 3, 32, 32)
    keep = torch.tensor([[0.0, 0.0, 1.0, 1.0]])
    with torch.no_grad():
        q_seq = net.sequence_q(x, keep)
        q2, hidden = net(x[:, 2])  # zero state at the first kept frame
        q3, _ = net(x[:, 3], hidden)
        q_unpadded = net.sequence_q(x, torch.ones(1, 4))
    torch.testing.assert_close(q_seq[:, 2], q2)
    torch.testing.assert_close(q_seq[:, 3], q3)
    assert not torch.allclose(q_unpadded[:, 2], q2)  # the padding would have mattered


def test_without_batch_norm_the_blocks_are_conv_relu_and_train_mode_changes_nothing():
    torch.manual_seed(0)
    net = QNetwork((3, 64, 64), 6, batch_norm=False)
    kinds = [type(m).__name__ for m in net.trunk]
    assert kinds == ["Conv2d", "ReLU"] * 3 + ["Flatten"]
    x = torch.rand(4, 3, 64, 64)
    with torch.no_grad():
        q_train = net.train()(x)[0]
        q_eval = net.eval()(x)[0]
    assert torch.equal(q_train, q_eval)
    # with BatchNorm, the same frames give other Q-values in the two modes
    bn = QNetwork((3, 64, 64), 6)
    with torch.no_grad():
        assert not torch.allclose(bn.train()(x)[0], bn.eval()(x)[0])
