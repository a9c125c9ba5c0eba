<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="zh_CN">
<context>
    <name>LoopText</name>
    <message>
        <source>%1 at t = %2 s (odometry clock)</source>
        <translation>%1 于 t = %2 s（里程计时钟）</translation>
    </message>
    <message>
        <source>Loop</source>
        <translation>回环</translation>
    </message>
    <message>
        <source>Kind</source>
        <translation>类型</translation>
    </message>
    <message>
        <source>Status</source>
        <translation>状态</translation>
    </message>
    <message>
        <source>Votes</source>
        <translation>票数</translation>
    </message>
    <message>
        <source>ICP fitness</source>
        <translation>ICP 匹配度</translation>
    </message>
    <message>
        <source>ICP RMSE (m)</source>
        <translation>ICP 均方根误差 (m)</translation>
    </message>
    <message>
        <source>RANSAC residual (m)</source>
        <translation>RANSAC 残差 (m)</translation>
    </message>
    <message>
        <source>Reason</source>
        <translation>原因</translation>
    </message>
    <message>
        <source>accepted</source>
        <translation>已接受</translation>
    </message>
    <message>
        <source>rejected</source>
        <translation>已拒绝</translation>
    </message>
    <message>
        <source> (manual)</source>
        <translation>（手动）</translation>
    </message>
    <message>
        <source> (by user)</source>
        <translation>（用户决定）</translation>
    </message>
    <message>
        <source>inter-session</source>
        <translation>架次间</translation>
    </message>
    <message>
        <source>intra-session</source>
        <translation>架次内</translation>
    </message>
    <message>
        <source>descriptor: %1 votes, %2 consistent triangle pairs, plane overlap %3&lt;br&gt;</source>
        <translation>描述子：%1 票，%2 个一致三角形对，平面重叠 %3&lt;br&gt;</translation>
    </message>
    <message>
        <source>ICP: fitness %1, RMSE %2 m, moved the guess by %3 m&lt;br&gt;</source>
        <translation>ICP：匹配度 %1，均方根误差 %2 m，初值修正 %3 m&lt;br&gt;</translation>
    </message>
    <message>
        <source>transform: %1 m, %2°&lt;br&gt;</source>
        <translation>变换：%1 m，%2°&lt;br&gt;</translation>
    </message>
    <message>
        <source>odometry disagreement %1 m&lt;br&gt;</source>
        <translation>与里程计偏差 %1 m&lt;br&gt;</translation>
    </message>
    <message>
        <source>RANSAC residual %1 m&lt;br&gt;</source>
        <translation>RANSAC 残差 %1 m&lt;br&gt;</translation>
    </message>
    <message>
        <source>&lt;b&gt;accepted&lt;/b&gt;</source>
        <translation>&lt;b&gt;已接受&lt;/b&gt;</translation>
    </message>
    <message>
        <source>&lt;b&gt;rejected&lt;/b&gt;: %1</source>
        <translation>&lt;b&gt;已拒绝&lt;/b&gt;：%1</translation>
    </message>
    <message>
        <source>tilt between the odometry frames %1°&lt;br&gt;</source>
        <translation>里程计坐标系之间的倾角 %1°&lt;br&gt;</translation>
    </message>
    <message>
        <source>disagreement with the RTK-only placement %1 m&lt;br&gt;</source>
        <translation>与仅 RTK 定位的偏差 %1 m&lt;br&gt;</translation>
    </message>
    <message>
        <source>ICP translation σ %1 m (best direction) to %2 m (worst)&lt;br&gt;</source>
        <translation>ICP 平移 σ：%1 m（最佳方向）至 %2 m（最差方向）&lt;br&gt;</translation>
    </message>
</context>
<context>
    <name>ParameterHelp</name>
    <message>
        <source>A new keyframe after this much travel</source>
        <translation>移动这么远后取一个新关键帧</translation>
    </message>
    <message>
        <source>… or after this much rotation</source>
        <translation>……或旋转这么多之后</translation>
    </message>
    <message>
        <source>Share of a submap&apos;s points that must find a plane in the other for a loop</source>
        <translation>一个子图中须在另一子图里找到平面的点所占比例，才算回环</translation>
    </message>
    <message>
        <source>Point-to-plane RMSE a verified loop may have</source>
        <translation>已验证回环允许的点到平面 RMSE</translation>
    </message>
    <message>
        <source>Inter-session loops must agree with the sessions&apos; RTK-only placement (within %1 m plus %2 of the path)</source>
        <translation>跨架次回环须与各架次仅凭 RTK 的定位一致（误差在 %1 m 加路径长度的 %2 以内）</translation>
    </message>
    <message>
        <source>Where the descriptor links two sessions by fewer than %1 loops, keyframes their RTK places within %2 m (%3 m where none are that close) are proposed as loops and verified by ICP</source>
        <translation>描述子连接两个架次的回环少于 %1 个时，RTK 定位相距 %2 m 以内（若无如此接近者则为 %3 m 以内）的关键帧被提议为回环，并由 ICP 验证</translation>
    </message>
    <message>
        <source>After the rigid placement in the root frame, a pose graph of the odometry and the accepted loops (no RTK) closes the drift where the sessions meet</source>
        <translation>在根坐标系中刚性放置之后，由里程计和已接受回环（不含 RTK）组成的位姿图消除架次交汇处的漂移</translation>
    </message>
    <message>
        <source>A loop may turn one level odometry frame into the other by at most this about a horizontal axis (180: off, for odometry without an IMU)</source>
        <translation>回环绕水平轴把一个水平的里程计坐标系转到另一个时，最多允许这么大角度（180：关闭，用于没有 IMU 的里程计）</translation>
    </message>
    <message>
        <source>Two loops agree on a session pair&apos;s transform within this (plus %1 of the path)</source>
        <translation>两个回环对架次对变换的估计相差在此值以内（加路径长度的 %1）即视为一致</translation>
    </message>
    <message>
        <source>v_th: the start-up window begins at the first speed above this</source>
        <translation>v_th：启动窗口从速度首次超过此值时开始</translation>
    </message>
    <message>
        <source>T: length of the start-up window (refinement and RTK-to-scene fit)</source>
        <translation>T：启动窗口的长度（用于精化和 RTK 到场景的拟合）</translation>
    </message>
    <message>
        <source>Seconds of motion the DTW compares (longer windows pick up odometry scale error)</source>
        <translation>DTW 比较的运动时长（窗口越长越容易受里程计尺度误差影响）</translation>
    </message>
    <message>
        <source>Least σ of the refined clock offset (the pooled fit&apos;s own σ when larger), carried into the RTK covariance along the track (σ² v²)</source>
        <translation>精化后时钟偏移的最小 σ（合并拟合自身的 σ 更大时取后者），沿航迹计入 RTK 协方差（σ² v²）</translation>
    </message>
    <message>
        <source>The chosen clock offset refined on every RTK-fixed segment at once (similarity plus drift per segment); off: the start-up or window estimate as it is</source>
        <translation>所选时钟偏移在所有 RTK 固定解段上一次性精化（相似变换加每段漂移）；关闭：直接使用启动窗口或分窗口的估计</translation>
    </message>
    <message>
        <source>A session whose clock offset σ exceeds this is flagged clock_offset_uncertain</source>
        <translation>时钟偏移 σ 超过此值的架次标记为 clock_offset_uncertain</translation>
    </message>
    <message>
        <source>A session whose clock offset σ times its flying speed (90th percentile) exceeds this is flagged clock_offset_uncertain</source>
        <translation>时钟偏移 σ 乘以飞行速度（第 90 百分位）超过此值的架次标记为 clock_offset_uncertain</translation>
    </message>
    <message>
        <source>Off: RTK is used with its raw timestamps</source>
        <translation>关闭：RTK 使用其原始时间戳</translation>
    </message>
    <message>
        <source>Off: LiDAR-only (odometry and loops)</source>
        <translation>关闭：仅用激光雷达（里程计和回环）</translation>
    </message>
    <message>
        <source>Cauchy loss scale of the loop factors, in whitened units</source>
        <translation>回环因子 Cauchy 损失的尺度，以白化单位计</translation>
    </message>
    <message>
        <source>Huber loss scale of the RTK factors, in whitened units</source>
        <translation>RTK 因子 Huber 损失的尺度，以白化单位计</translation>
    </message>
    <message>
        <source>On: roll and pitch between keyframes held to the tilt σ below (LIO front ends); off: they drift like yaw</source>
        <translation>开启：关键帧之间的横滚和俯仰受下面的倾斜 σ 约束（LIO 前端）；关闭：它们像航向一样漂移</translation>
    </message>
    <message>
        <source>Roll / pitch uncertainty between two keyframes of an IMU-aided front end</source>
        <translation>IMU 辅助前端两个关键帧之间横滚 / 俯仰的不确定度</translation>
    </message>
    <message>
        <source>Absolute roll / pitch error of an IMU-aided front end; each keyframe keeps its up axis within it</source>
        <translation>IMU 辅助前端横滚 / 俯仰的绝对误差；每个关键帧的竖直轴保持在此范围内</translation>
    </message>
    <message>
        <source>RTK factors of a fixed solution within this window share one receiver error and weigh as one measurement</source>
        <translation>此时间窗口内固定解的 RTK 因子共享同一接收机误差，合计按一次测量加权</translation>
    </message>
    <message>
        <source>How long a float / single solution&apos;s error stays correlated; its factors within this window weigh as one measurement</source>
        <translation>浮点解 / 单点解误差保持相关的时长；此窗口内的因子合计按一次测量加权</translation>
    </message>
    <message>
        <source>A stretch held by no fixed RTK and no loop is flagged when the session&apos;s odometry, measured where fixed RTK checks it, drifts more than this over such a stretch</source>
        <translation>既无固定解 RTK 也无回环约束的航段，若该架次里程计（在有固定解 RTK 检核处测得）在同样长度的航段上漂移超过此值，则被标记</translation>
    </message>
    <message>
        <source>On: a frame&apos;s plane factor counts every plane cluster it touches; off: one measurement per frame, as the paper writes it</source>
        <translation>开启：一帧的平面因子计入它接触的每个平面簇；关闭：每帧一次测量，与论文一致</translation>
    </message>
    <message>
        <source>A voxel is a plane when sqrt(λ3) of its points is below this</source>
        <translation>体素内点的 sqrt(λ3) 低于此值时视为平面</translation>
    </message>
    <message>
        <source>The planarity test tightens down to this</source>
        <translation>平面性检验逐步收紧到此值</translation>
    </message>
    <message>
        <source>The fine stage&apos;s RTK factors of a fixed solution within this window weigh as one measurement; longer lets the planes set the sessions&apos; relative alignment</source>
        <translation>精细阶段中此窗口内固定解的 RTK 因子合计按一次测量加权；窗口越长，架次间的相对对齐越由平面决定</translation>
    </message>
    <message>
        <source>A fine step that makes the plane map thicker than this share is dropped and ends the stage</source>
        <translation>使平面地图变厚超过此比例的精细步骤被丢弃，并结束该阶段</translation>
    </message>
    <message>
        <source>Root voxel of the plane map (split up to twice)</source>
        <translation>平面地图的根体素（最多再细分两次）</translation>
    </message>
    <message>
        <source>A fine step that thickens the map is halved this many times before it is dropped</source>
        <translation>使地图变厚的精细步骤在被丢弃前最多减半这么多次</translation>
    </message>
    <message>
        <source>Most re-association iterations</source>
        <translation>重新关联的最多迭代次数</translation>
    </message>
    <message>
        <source>Consistent loops a session pair needs to be joined</source>
        <translation>一对架次被连接所需的一致回环数</translation>
    </message>
    <message>
        <source>Occupied %1 m height bins a BTC keypoint cell needs</source>
        <translation>BTC 关键点单元所需的已占用 %1 m 高度分箱数</translation>
    </message>
    <message>
        <source>Nearest database triangles each query triangle votes for</source>
        <translation>每个查询三角形投票的最近数据库三角形数</translation>
    </message>
    <message>
        <source>A query searches at most this many of its triangles, spread evenly (0: all)</source>
        <translation>一次查询最多搜索这么多个三角形，均匀选取（0：全部）</translation>
    </message>
</context>
<context>
    <name>ParameterLabels</name>
    <message>
        <source>Keyframe distance</source>
        <translation>关键帧间距</translation>
    </message>
    <message>
        <source>Keyframe rotation</source>
        <translation>关键帧旋转</translation>
    </message>
    <message>
        <source>ICP minimum fitness</source>
        <translation>ICP 最小匹配率</translation>
    </message>
    <message>
        <source>ICP maximum RMSE</source>
        <translation>ICP 最大均方根误差</translation>
    </message>
    <message>
        <source>RTK gate on inter loops</source>
        <translation>架次间回环的 RTK 门限</translation>
    </message>
    <message>
        <source>RTK-proposed loops</source>
        <translation>RTK 提议的回环</translation>
    </message>
    <message>
        <source>Bend sessions onto each other</source>
        <translation>架次间弯曲对齐</translation>
    </message>
    <message>
        <source>Loop tilt limit</source>
        <translation>回环倾角上限</translation>
    </message>
    <message>
        <source>RANSAC tolerance</source>
        <translation>RANSAC 容差</translation>
    </message>
    <message>
        <source>Motion threshold</source>
        <translation>运动阈值</translation>
    </message>
    <message>
        <source>Motion window</source>
        <translation>运动窗口</translation>
    </message>
    <message>
        <source>DTW window</source>
        <translation>DTW 窗口</translation>
    </message>
    <message>
        <source>Clock offset uncertainty floor</source>
        <translation>时钟偏差不确定度下限</translation>
    </message>
    <message>
        <source>Refine the offset over the whole flight</source>
        <translation>在整个航程上精化时钟偏差</translation>
    </message>
    <message>
        <source>Clock offset σ limit</source>
        <translation>时钟偏差 σ 上限</translation>
    </message>
    <message>
        <source>Clock offset along-track limit</source>
        <translation>时钟偏差沿航迹上限</translation>
    </message>
    <message>
        <source>Estimate the clock offset</source>
        <translation>估计时钟偏差</translation>
    </message>
    <message>
        <source>Use RTK</source>
        <translation>使用 RTK</translation>
    </message>
    <message>
        <source>Loop robust scale</source>
        <translation>回环鲁棒尺度</translation>
    </message>
    <message>
        <source>RTK robust scale</source>
        <translation>RTK 鲁棒尺度</translation>
    </message>
    <message>
        <source>Odometry sees gravity (IMU)</source>
        <translation>里程计可观测重力（IMU）</translation>
    </message>
    <message>
        <source>Odometry tilt σ</source>
        <translation>里程计倾角 σ</translation>
    </message>
    <message>
        <source>Odometry gravity σ</source>
        <translation>里程计重力 σ</translation>
    </message>
    <message>
        <source>RTK fixed error correlation</source>
        <translation>RTK 固定解误差相关时间</translation>
    </message>
    <message>
        <source>RTK float error correlation</source>
        <translation>RTK 浮点解误差相关时间</translation>
    </message>
    <message>
        <source>Unheld-stretch error limit</source>
        <translation>无约束航段误差上限</translation>
    </message>
    <message>
        <source>Plane factor per cluster</source>
        <translation>按平面簇的平面因子</translation>
    </message>
    <message>
        <source>Planarity, first iteration</source>
        <translation>平面度（首次迭代）</translation>
    </message>
    <message>
        <source>Planarity, last iteration</source>
        <translation>平面度（末次迭代）</translation>
    </message>
    <message>
        <source>RTK fixed correlation, fine stage</source>
        <translation>RTK 固定解相关时间（精配准）</translation>
    </message>
    <message>
        <source>Thicker-step tolerance</source>
        <translation>增厚步容差</translation>
    </message>
    <message>
        <source>Plane map voxel</source>
        <translation>平面地图体素</translation>
    </message>
    <message>
        <source>Step halvings</source>
        <translation>步长减半次数</translation>
    </message>
    <message>
        <source>Fine iterations</source>
        <translation>精配准迭代次数</translation>
    </message>
    <message>
        <source>Loops per session pair</source>
        <translation>每对架次的回环数</translation>
    </message>
    <message>
        <source>Keypoint height bins</source>
        <translation>关键点高度分箱数</translation>
    </message>
    <message>
        <source>Retrieval neighbours per triangle</source>
        <translation>每个三角形的检索近邻数</translation>
    </message>
    <message>
        <source>Triangles per query</source>
        <translation>每次查询的三角形数</translation>
    </message>
</context>
<context>
    <name>main</name>
    <message>
        <source>Multi-session UAV LiDAR map fusion</source>
        <translation>多架次无人机激光雷达地图融合</translation>
    </message>
    <message>
        <source>Open the built-in demo project.</source>
        <translation>打开内置演示项目。</translation>
    </message>
    <message>
        <source>Save a screenshot of the main window and quit.</source>
        <translation>保存主窗口截图并退出。</translation>
    </message>
    <message>
        <source>A project file to open.</source>
        <translation>要打开的项目文件。</translation>
    </message>
</context>
<context>
    <name>umf::ui::AboutDialog</name>
    <message>
        <source>About UAV-MapFusion</source>
        <translation>关于 UAV-MapFusion</translation>
    </message>
    <message>
        <source>&lt;h2&gt;UAV-MapFusion %1&lt;/h2&gt;&lt;p&gt;RTK-aligned, uncertainty-aware coarse-to-fine multi-session UAV LiDAR mapping.&lt;/p&gt;</source>
        <translation>&lt;h2&gt;UAV-MapFusion %1&lt;/h2&gt;&lt;p&gt;基于 RTK 对齐、顾及不确定性的由粗到精多架次无人机激光雷达建图。&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;b&gt;Built with&lt;/b&gt;&lt;br&gt;%1</source>
        <translation>&lt;b&gt;构建所用库&lt;/b&gt;&lt;br&gt;%1</translation>
    </message>
</context>
<context>
    <name>umf::ui::CheckpointsPanel</name>
    <message>
        <source>roof corner</source>
        <translation>屋角</translation>
    </message>
    <message>
        <source>ground</source>
        <translation>地面</translation>
    </message>
    <message>
        <source>RMSE_V %1 m over %2 (mean dz %3 m)</source>
        <translation>RMSE_V %1 m，共 %2 个（平均 dz %3 m）</translation>
    </message>
    <message>
        <source>RMSE_V not assessed</source>
        <translation>RMSE_V 未评估</translation>
    </message>
    <message>
        <source>RMSE_H %1 m over %2</source>
        <translation>RMSE_H %1 m，共 %2 个</translation>
    </message>
    <message>
        <source>RMSE_H not assessed (no roof corner resolved)</source>
        <translation>RMSE_H 未评估（未解析出屋角）</translation>
    </message>
    <message>
        <source>RMSE_3D %1 m</source>
        <translation>RMSE_3D %1 m</translation>
    </message>
    <message>
        <source>Import Checkpoints…</source>
        <translation>导入检查点…</translation>
    </message>
    <message>
        <source>A CSV of surveyed checkpoints: id, E, N, h (UTM) or id, lat, lon, h (EPSG:4979), with a &apos;# crs:&apos; line</source>
        <translation>实测检查点 CSV：id, E, N, h（UTM）或 id, lat, lon, h（EPSG:4979），并带有 &apos;# crs:&apos; 行</translation>
    </message>
    <message>
        <source>Show in viewport</source>
        <translation>在视图中显示</translation>
    </message>
    <message>
        <source>No checkpoints in the project.</source>
        <translation>项目中没有检查点。</translation>
    </message>
    <message>
        <source>Id</source>
        <translation>编号</translation>
    </message>
    <message>
        <source>Kind</source>
        <translation>类型</translation>
    </message>
    <message>
        <source>Points</source>
        <translation>点数</translation>
    </message>
    <message>
        <source>dz (m)</source>
        <translation>dz (m)</translation>
    </message>
    <message>
        <source>dz before (m)</source>
        <translation>之前 dz (m)</translation>
    </message>
    <message>
        <source>dE (m)</source>
        <translation>dE (m)</translation>
    </message>
    <message>
        <source>dN (m)</source>
        <translation>dN (m)</translation>
    </message>
    <message>
        <source>σ_v (m)</source>
        <translation>σ_v (m)</translation>
    </message>
    <message>
        <source>dz = map surface − checkpoint height; blue: map below · white: on it · red: above (±%1 m)</source>
        <translation>dz = 地图表面 − 检查点高程；蓝：地图偏低 · 白：一致 · 红：偏高（±%1 m）</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; could not be read: %2</source>
        <translation>无法读取 &lt;b&gt;%1&lt;/b&gt;：%2</translation>
    </message>
    <message numerus="yes">
        <source>%n checkpoint(s) from %1</source>
        <translation>
            <numerusform>来自 %1 的 %n 个检查点</numerusform>
        </translation>
    </message>
    <message>
        <source>before the last step: %1</source>
        <translation>上一步之前：%1</translation>
    </message>
    <message>
        <source>not covered</source>
        <translation>未覆盖</translation>
    </message>
    <message>
        <source>The accuracy class tested: the largest RMSE_V the map may have (ASPRS Edition 2); — : none</source>
        <translation>检验的精度等级：地图允许的最大 RMSE_V（ASPRS 第 2 版）；—：不检验</translation>
    </message>
    <message>
        <source>The accuracy class tested: the largest RMSE_H the map may have; — : none</source>
        <translation>检验的精度等级：地图允许的最大 RMSE_H；—：不检验</translation>
    </message>
    <message>
        <source>Class RMSE_V ≤</source>
        <translation>等级 RMSE_V ≤</translation>
    </message>
    <message>
        <source>RMSE_H ≤</source>
        <translation>RMSE_H ≤</translation>
    </message>
    <message>
        <source>%1 meets the %2 cm class</source>
        <translation>%1 满足 %2 cm 等级</translation>
    </message>
    <message>
        <source>%1 does not meet the %2 cm class</source>
        <translation>%1 不满足 %2 cm 等级</translation>
    </message>
</context>
<context>
    <name>umf::ui::ClusterDialog</name>
    <message>
        <source>Run on Cluster</source>
        <translation>在集群上运行</translation>
    </message>
    <message>
        <source>the project&apos;s .umf-cache</source>
        <translation>项目的 .umf-cache</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>步骤</translation>
    </message>
    <message>
        <source>State</source>
        <translation>状态</translation>
    </message>
    <message>
        <source>Write Scripts</source>
        <translation>写出脚本</translation>
    </message>
    <message>
        <source>Submit to Slurm</source>
        <translation>提交到 Slurm</translation>
    </message>
    <message>
        <source>Run Here</source>
        <translation>在本机运行</translation>
    </message>
    <message>
        <source>Open Output Folder</source>
        <translation>打开输出文件夹</translation>
    </message>
    <message>
        <source>Output folder</source>
        <translation>输出文件夹</translation>
    </message>
    <message>
        <source>Cache folder (shared)</source>
        <translation>缓存文件夹（共享）</translation>
    </message>
    <message>
        <source>Map parts</source>
        <translation>地图分块数</translation>
    </message>
    <message>
        <source>Slurm partition</source>
        <translation>Slurm 分区</translation>
    </message>
    <message>
        <source>Slurm account</source>
        <translation>Slurm 账户</translation>
    </message>
    <message>
        <source>batch finished with exit code %1</source>
        <translation>batch 已结束，退出码 %1</translation>
    </message>
    <message>
        <source>A workflow command is still running</source>
        <translation>仍有工作流命令在运行</translation>
    </message>
    <message>
        <source>Save the project first: the workflow reads the project file</source>
        <translation>请先保存项目：工作流读取的是项目文件</translation>
    </message>
    <message>
        <source>Choose an output folder first</source>
        <translation>请先选择输出文件夹</translation>
    </message>
    <message>
        <source>%1 is missing: it runs the workflow</source>
        <translation>缺少 %1：工作流由它运行</translation>
    </message>
    <message>
        <source>done</source>
        <translation>完成</translation>
    </message>
    <message>
        <source>missing</source>
        <translation>缺失</translation>
    </message>
    <message>
        <source>Complete: map, poses and report.json are in %1</source>
        <translation>已完成：地图、位姿和 report.json 位于 %1</translation>
    </message>
    <message>
        <source>Session / part</source>
        <translation>架次 / 分块</translation>
    </message>
    <message>
        <source>Load into Project</source>
        <translation>载入到项目</translation>
    </message>
    <message>
        <source>Runs the project here to the fine stage, its scene graph read from the workflow&apos;s cache (a workflow on the project&apos;s own cache only)</source>
        <translation>在本机将项目运行到精细阶段，场景图从工作流缓存读取（仅限使用项目自身缓存的工作流）</translation>
    </message>
</context>
<context>
    <name>umf::ui::ExportDialog</name>
    <message>
        <source>Export Map and Trajectories</source>
        <translation>导出地图和轨迹</translation>
    </message>
    <message>
        <source>LAS 1.4 (point format 7: intensity, RGB, GPS time, session id)</source>
        <translation>LAS 1.4（点格式 7：强度、RGB、GPS 时间、架次编号）</translation>
    </message>
    <message>
        <source>PLY (binary, same attributes)</source>
        <translation>PLY（二进制，属性相同）</translation>
    </message>
    <message>
        <source>UTM (zone chosen from the project origin)</source>
        <translation>UTM（按项目原点自动选择分带）</translation>
    </message>
    <message>
        <source>Local ENU (the project origin)</source>
        <translation>局部 ENU（项目原点）</translation>
    </message>
    <message>
        <source>Sessions without RTK are always written in local ENU</source>
        <translation>没有 RTK 的架次总是以局部 ENU 写出</translation>
    </message>
    <message>
        <source>One file per session</source>
        <translation>每个架次一个文件</translation>
    </message>
    <message>
        <source>Trajectories (TUM and CSV with latitude / longitude)</source>
        <translation>轨迹（TUM 及含经纬度的 CSV）</translation>
    </message>
    <message>
        <source>Export Folder</source>
        <translation>导出文件夹</translation>
    </message>
    <message>
        <source>Export</source>
        <translation>导出</translation>
    </message>
    <message>
        <source>Formats</source>
        <translation>格式</translation>
    </message>
    <message>
        <source>Coordinates</source>
        <translation>坐标系</translation>
    </message>
    <message>
        <source>Files</source>
        <translation>文件</translation>
    </message>
    <message>
        <source>Folder</source>
        <translation>文件夹</translation>
    </message>
    <message>
        <source>Export cancelled</source>
        <translation>导出已取消</translation>
    </message>
    <message>
        <source>Export failed: %1</source>
        <translation>导出失败：%1</translation>
    </message>
    <message>
        <source>Choose a folder first</source>
        <translation>请先选择文件夹</translation>
    </message>
    <message>
        <source>Nothing to export: choose a format</source>
        <translation>没有可导出的内容：请选择格式</translation>
    </message>
    <message>
        <source>Busy, or nothing computed yet: run the stages first</source>
        <translation>正忙，或尚未计算：请先运行各阶段</translation>
    </message>
    <message numerus="yes">
        <source>Wrote %n file(s), %1 points, CRS %2:
%3</source>
        <translation>
            <numerusform>已写出 %n 个文件，%1 个点，坐标系 %2：
%3</numerusform>
        </translation>
    </message>
</context>
<context>
    <name>umf::ui::LoopsPanel</name>
    <message>
        <source>All loops</source>
        <translation>全部回环</translation>
    </message>
    <message>
        <source>Accepted</source>
        <translation>已接受</translation>
    </message>
    <message>
        <source>Rejected</source>
        <translation>已拒绝</translation>
    </message>
    <message>
        <source>Inter-session</source>
        <translation>架次间</translation>
    </message>
    <message>
        <source>Intra-session</source>
        <translation>架次内</translation>
    </message>
    <message>
        <source>Manual</source>
        <translation>手动</translation>
    </message>
    <message>
        <source>Decided by the user</source>
        <translation>用户决定的</translation>
    </message>
    <message>
        <source>Filter by session or reason…</source>
        <translation>按架次或原因筛选…</translation>
    </message>
    <message>
        <source>Reject</source>
        <translation>拒绝</translation>
    </message>
    <message>
        <source>Accept</source>
        <translation>接受</translation>
    </message>
    <message>
        <source>Add Manual Loop…</source>
        <translation>添加手动回环…</translation>
    </message>
    <message>
        <source>Reject the selected loops: the optimiser will not use them</source>
        <translation>拒绝所选回环：优化器将不使用它们</translation>
    </message>
    <message>
        <source>Accept the selected loops even where RANSAC disagrees</source>
        <translation>接受所选回环，即使 RANSAC 不同意</translation>
    </message>
    <message>
        <source>Forget your decision: ICP&apos;s and RANSAC&apos;s verdicts apply again</source>
        <translation>撤销您的决定：重新采用 ICP 和 RANSAC 的判定</translation>
    </message>
    <message>
        <source>Add a loop between two keyframes, verified by ICP from their current relative pose</source>
        <translation>在两个关键帧之间添加回环，由 ICP 从其当前相对位姿验证</translation>
    </message>
    <message>
        <source>%1 loops</source>
        <translation>%1 个回环</translation>
    </message>
    <message>
        <source>Add manual loop %1 ↔ %2</source>
        <translation>添加手动回环 %1 ↔ %2</translation>
    </message>
    <message>
        <source>Add Manual Loop</source>
        <translation>添加手动回环</translation>
    </message>
    <message>
        <source>Keys: A accept, R reject, U clear, J / K next / previous, Enter show the pair</source>
        <translation>按键：A 接受，R 拒绝，U 清除决定，J / K 下一个 / 上一个，Enter 在视图中显示这一对</translation>
    </message>
    <message>
        <source>First session</source>
        <translation>第一个架次</translation>
    </message>
    <message>
        <source>First keyframe</source>
        <translation>第一个关键帧</translation>
    </message>
    <message>
        <source>Second session</source>
        <translation>第二个架次</translation>
    </message>
    <message>
        <source>Second keyframe</source>
        <translation>第二个关键帧</translation>
    </message>
    <message>
        <source>Clear Decision</source>
        <translation>清除决定</translation>
    </message>
    <message>
        <source>Re-verify (ICP)</source>
        <translation>重新验证 (ICP)</translation>
    </message>
    <message>
        <source>Run ICP again on the selected loops with the current parameters</source>
        <translation>用当前参数对所选回环重新运行 ICP</translation>
    </message>
    <message numerus="yes">
        <source>Clear the decision on %n loop(s)</source>
        <translation>
            <numerusform>清除 %n 个回环的决定</numerusform>
        </translation>
    </message>
    <message>
        <source>Pick Manual Loop in Viewport</source>
        <translation>在视图中拾取手动回环</translation>
    </message>
    <message>
        <source>Click two keyframes on the trajectories in the viewport; their submaps are shown before ICP, then the loop is added</source>
        <translation>在视图中的轨迹上点击两个关键帧；先显示 ICP 之前的子地图，然后添加回环</translation>
    </message>
</context>
<context>
    <name>umf::ui::MainWindow</name>
    <message>
        <source>UAV-MapFusion</source>
        <translation>UAV-MapFusion</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>文件(&amp;F)</translation>
    </message>
    <message>
        <source>Load &amp;Demo Project</source>
        <translation>加载演示项目(&amp;D)</translation>
    </message>
    <message>
        <source>Open &amp;Recent</source>
        <translation>最近的项目(&amp;R)</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>退出(&amp;Q)</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>视图(&amp;V)</translation>
    </message>
    <message>
        <source>View</source>
        <translation>视图</translation>
    </message>
    <message>
        <source>Fit &amp;All</source>
        <translation>全部显示(&amp;A)</translation>
    </message>
    <message>
        <source>&amp;Top</source>
        <translation>俯视(&amp;T)</translation>
    </message>
    <message>
        <source>F&amp;ront</source>
        <translation>前视(&amp;R)</translation>
    </message>
    <message>
        <source>&amp;Side</source>
        <translation>侧视(&amp;S)</translation>
    </message>
    <message>
        <source>&amp;Iso</source>
        <translation>等轴测(&amp;I)</translation>
    </message>
    <message>
        <source>Height</source>
        <translation>高程</translation>
    </message>
    <message>
        <source>RGB</source>
        <translation>RGB 颜色</translation>
    </message>
    <message>
        <source>Intensity</source>
        <translation>强度</translation>
    </message>
    <message>
        <source>Session</source>
        <translation>架次</translation>
    </message>
    <message>
        <source>Colour the points by this attribute</source>
        <translation>按此属性为点着色</translation>
    </message>
    <message>
        <source> Colour: </source>
        <translation> 着色：</translation>
    </message>
    <message>
        <source>Larger Points</source>
        <translation>增大点</translation>
    </message>
    <message>
        <source>Smaller Points</source>
        <translation>缩小点</translation>
    </message>
    <message>
        <source>&amp;Eye-Dome Lighting</source>
        <translation>眼罩光照(&amp;E)</translation>
    </message>
    <message>
        <source>&amp;Settings</source>
        <translation>设置(&amp;S)</translation>
    </message>
    <message>
        <source>&amp;Preferences…</source>
        <translation>首选项(&amp;P)…</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>帮助(&amp;H)</translation>
    </message>
    <message>
        <source>&amp;About UAV-MapFusion</source>
        <translation>关于 UAV-MapFusion(&amp;A)</translation>
    </message>
    <message>
        <source>Log</source>
        <translation>日志</translation>
    </message>
    <message>
        <source>Click a point to inspect it.</source>
        <translation>点击一个点以查看其属性。</translation>
    </message>
    <message>
        <source>Point</source>
        <translation>点</translation>
    </message>
    <message>
        <source>Ready</source>
        <translation>就绪</translation>
    </message>
    <message>
        <source>Cancel</source>
        <translation>取消</translation>
    </message>
    <message>
        <source>Cancel the running step; results so far are kept</source>
        <translation>取消正在运行的步骤；已有结果将保留</translation>
    </message>
    <message>
        <source>%1: cancelled</source>
        <translation>%1：已取消</translation>
    </message>
    <message>
        <source>%1: done</source>
        <translation>%1：完成</translation>
    </message>
    <message>
        <source>Showing %1: %2 points</source>
        <translation>显示 %1：%2 个点</translation>
    </message>
    <message>
        <source>ERROR: %1</source>
        <translation>错误：%1</translation>
    </message>
    <message>
        <source>&lt;b&gt;Point %1&lt;/b&gt;&lt;br&gt;x %2 m&lt;br&gt;y %3 m&lt;br&gt;z %4 m&lt;br&gt;intensity %5</source>
        <translation>&lt;b&gt;点 %1&lt;/b&gt;&lt;br&gt;x %2 米&lt;br&gt;y %3 米&lt;br&gt;z %4 米&lt;br&gt;强度 %5</translation>
    </message>
    <message>
        <source>&amp;New Project</source>
        <translation>新建项目(&amp;N)</translation>
    </message>
    <message>
        <source>&amp;Open Project…</source>
        <translation>打开项目(&amp;O)…</translation>
    </message>
    <message>
        <source>&amp;Save</source>
        <translation>保存(&amp;S)</translation>
    </message>
    <message>
        <source>Save &amp;As…</source>
        <translation>另存为(&amp;A)…</translation>
    </message>
    <message>
        <source>Add Session &amp;Folders…</source>
        <translation>添加架次文件夹(&amp;F)…</translation>
    </message>
    <message>
        <source>Remove Selected Session</source>
        <translation>移除所选架次</translation>
    </message>
    <message>
        <source>&amp;Export Map and Trajectories…</source>
        <translation>导出地图和轨迹(&amp;E)…</translation>
    </message>
    <message>
        <source>Export Accuracy &amp;Report…</source>
        <translation>导出精度报告(&amp;R)…</translation>
    </message>
    <message>
        <source>Export Accuracy Report</source>
        <translation>导出精度报告</translation>
    </message>
    <message>
        <source>PDF (*.pdf);;HTML (*.html)</source>
        <translation>PDF (*.pdf);;HTML (*.html)</translation>
    </message>
    <message>
        <source>No accuracy report yet: run the pipeline first (or wait for it to finish).</source>
        <translation>尚无精度报告:请先运行处理流程(或等待其完成)。</translation>
    </message>
    <message>
        <source>Accuracy report written to %1</source>
        <translation>精度报告已写入 %1</translation>
    </message>
    <message>
        <source>The accuracy report could not be written: %1</source>
        <translation>无法写入精度报告:%1</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>编辑(&amp;E)</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>撤销(&amp;U)</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>重做(&amp;R)</translation>
    </message>
    <message>
        <source>&amp;Pipeline</source>
        <translation>处理流程(&amp;P)</translation>
    </message>
    <message>
        <source>Run &amp;Scene Graph</source>
        <translation>运行场景图(&amp;S)</translation>
    </message>
    <message>
        <source>Run &amp;RTK Alignment</source>
        <translation>运行 RTK 对齐(&amp;R)</translation>
    </message>
    <message>
        <source>Run &amp;Coarse Optimisation</source>
        <translation>运行粗优化(&amp;C)</translation>
    </message>
    <message>
        <source>&amp;Fine: One Step</source>
        <translation>精优化：单步(&amp;F)</translation>
    </message>
    <message>
        <source>Fine: To Con&amp;vergence</source>
        <translation>精优化：直至收敛(&amp;V)</translation>
    </message>
    <message>
        <source>Cancel the Running Step</source>
        <translation>取消正在运行的步骤</translation>
    </message>
    <message>
        <source>Show &amp;Before the Last Step</source>
        <translation>显示上一步之前(&amp;B)</translation>
    </message>
    <message>
        <source>Toggle between the map before and after the last step</source>
        <translation>在上一步之前和之后的地图间切换</translation>
    </message>
    <message>
        <source>Trajectories and &amp;Loops</source>
        <translation>轨迹和回环(&amp;L)</translation>
    </message>
    <message>
        <source>Show the &amp;Map</source>
        <translation>显示地图(&amp;M)</translation>
    </message>
    <message>
        <source>Sessions</source>
        <translation>架次</translation>
    </message>
    <message>
        <source>Loop review</source>
        <translation>回环审查</translation>
    </message>
    <message>
        <source>Overlap QA</source>
        <translation>重叠质检</translation>
    </message>
    <message>
        <source>Optimisation</source>
        <translation>优化</translation>
    </message>
    <message>
        <source>Scene graph</source>
        <translation>场景图</translation>
    </message>
    <message>
        <source>RTK alignment</source>
        <translation>RTK 对齐</translation>
    </message>
    <message>
        <source>&lt;opened project&gt;</source>
        <translation>&lt;已打开的项目&gt;</translation>
    </message>
    <message>
        <source>History</source>
        <translation>历史</translation>
    </message>
    <message>
        <source>%1 …</source>
        <translation>%1 …</translation>
    </message>
    <message>
        <source>%1: cancelled; the previous results are kept</source>
        <translation>%1：已取消；保留之前的结果</translation>
    </message>
    <message>
        <source>autosaved to %1</source>
        <translation>已自动保存到 %1</translation>
    </message>
    <message>
        <source>untitled</source>
        <translation>未命名</translation>
    </message>
    <message>
        <source>%1[*] — UAV-MapFusion</source>
        <translation>%1[*] — UAV-MapFusion</translation>
    </message>
    <message>
        <source>Preparing the demo project</source>
        <translation>正在准备演示项目</translation>
    </message>
    <message>
        <source>Open Project</source>
        <translation>打开项目</translation>
    </message>
    <message>
        <source>UAV-MapFusion projects (*.umf.json *.json)</source>
        <translation>UAV-MapFusion 项目 (*.umf.json *.json)</translation>
    </message>
    <message>
        <source>Recover Unsaved Changes</source>
        <translation>恢复未保存的更改</translation>
    </message>
    <message>
        <source>%1 has unsaved changes from a session that did not end normally. Recover them?</source>
        <translation>%1 有来自未正常结束的会话的未保存更改。要恢复吗？</translation>
    </message>
    <message>
        <source>Opening %1</source>
        <translation>正在打开 %1</translation>
    </message>
    <message>
        <source>recovered the unsaved changes of %1</source>
        <translation>已恢复 %1 的未保存更改</translation>
    </message>
    <message>
        <source>Busy: %1 is still running</source>
        <translation>正忙：%1 仍在运行</translation>
    </message>
    <message>
        <source>New Project</source>
        <translation>新建项目</translation>
    </message>
    <message>
        <source>Discard the unsaved changes of the open project?</source>
        <translation>放弃当前项目的未保存更改？</translation>
    </message>
    <message>
        <source>Save Project</source>
        <translation>保存项目</translation>
    </message>
    <message>
        <source>UAV-MapFusion projects (*.umf.json)</source>
        <translation>UAV-MapFusion 项目 (*.umf.json)</translation>
    </message>
    <message>
        <source>Could not save: %1</source>
        <translation>无法保存：%1</translation>
    </message>
    <message>
        <source>saved %1</source>
        <translation>已保存 %1</translation>
    </message>
    <message>
        <source>Add Session Folder</source>
        <translation>添加架次文件夹</translation>
    </message>
    <message>
        <source>Select a session in the session table first</source>
        <translation>请先在架次表中选择一个架次</translation>
    </message>
    <message>
        <source>Importing the sessions</source>
        <translation>正在导入架次</translation>
    </message>
    <message>
        <source>warning: %1</source>
        <translation>警告：%1</translation>
    </message>
    <message>
        <source>%1: %2 loops accepted, %3 rejected, plane thickness %4 mm%5</source>
        <translation>%1：接受 %2 个回环，拒绝 %3 个，平面厚度 %4 mm%5</translation>
    </message>
    <message>
        <source>, ATE %1 m</source>
        <translation>，ATE %1 m</translation>
    </message>
    <message>
        <source>Showing the map before: %1</source>
        <translation>显示之前的地图：%1</translation>
    </message>
    <message>
        <source>Showing the map after: %1</source>
        <translation>显示之后的地图：%1</translation>
    </message>
    <message>
        <source>The loop&apos;s submaps are not available while a step runs</source>
        <translation>步骤运行期间无法获取回环的子地图</translation>
    </message>
    <message>
        <source>Loop submaps after ICP (View → Show the Map to return)</source>
        <translation>ICP 之后的回环子地图（视图 → 显示地图 返回）</translation>
    </message>
    <message>
        <source>Loop submaps before ICP (View → Show the Map to return)</source>
        <translation>ICP 之前的回环子地图（视图 → 显示地图 返回）</translation>
    </message>
    <message>
        <source>height difference (m)</source>
        <translation>高差 (m)</translation>
    </message>
    <message>
        <source>Draped: %1 − %2 height difference</source>
        <translation>已叠加：%1 − %2 高差</translation>
    </message>
    <message>
        <source>exported %1</source>
        <translation>已导出 %1</translation>
    </message>
    <message>
        <source>&lt;br&gt;session %1 %2</source>
        <translation>&lt;br&gt;架次 %1 %2</translation>
    </message>
    <message>
        <source>Unsaved Changes</source>
        <translation>未保存的更改</translation>
    </message>
    <message>
        <source>Save the changes to the project before closing?</source>
        <translation>关闭前保存对项目的更改？</translation>
    </message>
    <message>
        <source>RTK uncertainty σ</source>
        <translation>RTK 不确定度 σ</translation>
    </message>
    <message>
        <source>RTK residual</source>
        <translation>RTK 残差</translation>
    </message>
    <message>
        <source>RTK sigma (m)</source>
        <translation>RTK σ (m)</translation>
    </message>
    <message>
        <source>RTK residual (m)</source>
        <translation>RTK 残差 (m)</translation>
    </message>
    <message>
        <source>Colour of session %1</source>
        <translation>架次 %1 的颜色</translation>
    </message>
    <message>
        <source>&lt;br&gt;scan %1 (t = %2 s)</source>
        <translation>&lt;br&gt;扫描 %1（t = %2 s）</translation>
    </message>
    <message>
        <source>root frame: the rigid placement bent onto %1 accepted loops in %2 scene(s) (%3 s)</source>
        <translation>根坐标系：刚性放置已按 %2 个场景中的 %1 个已接受回环进行形变校正（%3 秒）</translation>
    </message>
    <message>
        <source>Import &amp;Checkpoints…</source>
        <translation>导入检查点(&amp;C)…</translation>
    </message>
    <message>
        <source>Checkpoints</source>
        <translation>检查点</translation>
    </message>
    <message>
        <source>Import Checkpoints</source>
        <translation>导入检查点</translation>
    </message>
    <message>
        <source>Checkpoints (*.csv);;All files (*)</source>
        <translation>检查点 (*.csv);;所有文件 (*)</translation>
    </message>
    <message>
        <source>checkpoints: %1</source>
        <translation>检查点：%1</translation>
    </message>
    <message numerus="yes">
        <source>%n checkpoint(s) from %1</source>
        <translation>
            <numerusform>来自 %1 的 %n 个检查点</numerusform>
        </translation>
    </message>
    <message>
        <source>stage timings:
%1</source>
        <translation>阶段耗时：
%1</translation>
    </message>
    <message>
        <source>Manual loops need the scene graph&apos;s keyframes: run 1. Scene Graph first</source>
        <translation>手动回环需要场景图的关键帧：请先运行 1. 场景图</translation>
    </message>
    <message>
        <source>Manual loop: click the first keyframe on a trajectory (View → Show the Map cancels)</source>
        <translation>手动回环：在轨迹上点击第一个关键帧（视图 → 显示地图 可取消）</translation>
    </message>
    <message>
        <source>Manual loop cancelled</source>
        <translation>手动回环已取消</translation>
    </message>
    <message>
        <source>Manual loop: no other keyframe there; click on a trajectory</source>
        <translation>手动回环：此处没有其他关键帧；请点击轨迹</translation>
    </message>
    <message>
        <source>Manual loop: first keyframe %1; click the second</source>
        <translation>手动回环：第一个关键帧 %1；请点击第二个</translation>
    </message>
    <message>
        <source>Manual loop %1 ↔ %2: the submaps before ICP</source>
        <translation>手动回环 %1 ↔ %2：ICP 之前的子地图</translation>
    </message>
    <message>
        <source>Add Manual Loop</source>
        <translation>添加手动回环</translation>
    </message>
    <message>
        <source>%1.
Add this loop? ICP verifies it from this placement.</source>
        <translation>%1。
添加此回环？ICP 将从此位置开始验证。</translation>
    </message>
    <message>
        <source>&amp;Undo %1</source>
        <translation>撤销 %1(&amp;U)</translation>
    </message>
    <message>
        <source>&amp;Redo %1</source>
        <translation>重做 %1(&amp;R)</translation>
    </message>
    <message>
        <source>Trajectories in their session&apos;s colour, stretches held by no fixed RTK and no loop in orange, accepted loops yellow, rejected ones red</source>
        <translation>轨迹按其架次颜色显示，既无固定解 RTK 也无回环约束的航段显示为橙色，已接受的回环为黄色，已拒绝的为红色</translation>
    </message>
    <message>
        <source>Run on C&amp;luster…</source>
        <translation>在集群上运行(&amp;L)…</translation>
    </message>
    <message>
        <source>the batch workflow is complete: map, poses and report.json in %1</source>
        <translation>批处理工作流已完成：地图、位姿和 report.json 位于 %1</translation>
    </message>
    <message>
        <source>loading the batch workflow&apos;s result: its scene graph from the project&apos;s cache, then the RTK, coarse and fine stages here</source>
        <translation>正在载入批处理工作流的结果：场景图取自项目缓存，随后在本机运行 RTK、粗优化和精细优化阶段</translation>
    </message>
</context>
<context>
    <name>umf::ui::OptimisationPanel</name>
    <message>
        <source>Open a project, then run the stages in order.</source>
        <translation>打开项目，然后依次运行各阶段。</translation>
    </message>
    <message>
        <source>1. Scene Graph</source>
        <translation>1. 场景图</translation>
    </message>
    <message>
        <source>Keyframes, BTC place recognition, ICP-verified loops, session graph</source>
        <translation>关键帧、BTC 场景识别、ICP 验证的回环、架次图</translation>
    </message>
    <message>
        <source>2. RTK Alignment</source>
        <translation>2. RTK 对齐</translation>
    </message>
    <message>
        <source>Clock offset by DTW, local GP with uncertainty, RTK-to-scene transform</source>
        <translation>DTW 时钟偏移、带不确定性的局部高斯过程、RTK 到场景的变换</translation>
    </message>
    <message>
        <source>3. Coarse</source>
        <translation>3. 粗优化</translation>
    </message>
    <message>
        <source>Pose graph: odometry, loops and RTK, each weighted by its uncertainty</source>
        <translation>位姿图：里程计、回环和 RTK，各按其不确定性加权</translation>
    </message>
    <message>
        <source>4. Fine: One Step</source>
        <translation>4. 精优化：单步</translation>
    </message>
    <message>
        <source>One plane re-association iteration (with a tighter planarity test)</source>
        <translation>一次平面重新关联迭代（平面性判据更严格）</translation>
    </message>
    <message>
        <source>Fine: To Convergence</source>
        <translation>精优化：直至收敛</translation>
    </message>
    <message>
        <source>Iterate the fine stage until the map stops getting sharper</source>
        <translation>迭代精优化直到地图不再变得更清晰</translation>
    </message>
    <message>
        <source>Reset to %1</source>
        <translation>重置到%1</translation>
    </message>
    <message>
        <source>Discard every result after the chosen stage</source>
        <translation>丢弃所选阶段之后的所有结果</translation>
    </message>
    <message>
        <source>Reset</source>
        <translation>重置</translation>
    </message>
    <message>
        <source>Discard the results after that stage</source>
        <translation>丢弃该阶段之后的结果</translation>
    </message>
    <message>
        <source>Step</source>
        <translation>步骤</translation>
    </message>
    <message>
        <source>Loops ✓ / ✗</source>
        <translation>回环 ✓ / ✗</translation>
    </message>
    <message>
        <source>Cost</source>
        <translation>代价</translation>
    </message>
    <message>
        <source>Plane thickness (mm)</source>
        <translation>平面厚度 (mm)</translation>
    </message>
    <message>
        <source>ATE (m)</source>
        <translation>ATE (m)</translation>
    </message>
    <message>
        <source>ATE aligned (m)</source>
        <translation>对齐后 ATE (m)</translation>
    </message>
    <message>
        <source>Overlap |dz| 95 % (m)</source>
        <translation>重叠 |dz| 95 % (m)</translation>
    </message>
    <message>
        <source>Results</source>
        <translation>结果</translation>
    </message>
    <message>
        <source>Parameters</source>
        <translation>参数</translation>
    </message>
    <message>
        <source>Scene graph</source>
        <translation>场景图</translation>
    </message>
    <message>
        <source>RTK alignment</source>
        <translation>RTK 对齐</translation>
    </message>
    <message>
        <source>Coarse</source>
        <translation>粗优化</translation>
    </message>
    <message>
        <source>Fine</source>
        <translation>精优化</translation>
    </message>
    <message>
        <source>
Range %1 … %2; changing it redoes the %3 onwards.</source>
        <translation>
范围 %1 … %2；修改后将从%3起重新计算。</translation>
    </message>
    <message>
        <source>Reached: &lt;b&gt;%1&lt;/b&gt;.</source>
        <translation>已完成：&lt;b&gt;%1&lt;/b&gt;。</translation>
    </message>
    <message>
        <source> The fine stage has converged.</source>
        <translation> 精优化已收敛。</translation>
    </message>
    <message>
        <source> More fine steps possible.</source>
        <translation> 还可继续精优化。</translation>
    </message>
    <message>
        <source>&lt;br&gt;scene %1: coarse cost %2 → %3 in %4 iterations</source>
        <translation>&lt;br&gt;场景 %1：粗优化代价 %2 → %3，%4 次迭代</translation>
    </message>
    <message>
        <source>; fine: %1 steps, %2 planes, last: %3</source>
        <translation>；精优化：%1 步，%2 个平面，最后：%3</translation>
    </message>
    <message>
        <source>Map sharpness</source>
        <translation>地图清晰度</translation>
    </message>
    <message>
        <source>step</source>
        <translation>步骤</translation>
    </message>
    <message>
        <source>plane thickness (mm)</source>
        <translation>平面厚度 (mm)</translation>
    </message>
    <message>
        <source>thickness</source>
        <translation>厚度</translation>
    </message>
    <message>
        <source>after the step</source>
        <translation>该步之后</translation>
    </message>
    <message>
        <source>Accuracy against the truth</source>
        <translation>相对真值的精度</translation>
    </message>
    <message>
        <source>ATE (cm)</source>
        <translation>ATE (cm)</translation>
    </message>
    <message>
        <source>ATE</source>
        <translation>ATE</translation>
    </message>
    <message>
        <source>Checkpoints RMSE_V (m)</source>
        <translation>检查点 RMSE_V (m)</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;i&gt;A step is running: its results appear when it ends; Cancel (status bar) keeps the results so far.&lt;/i&gt;</source>
        <translation>&lt;br&gt;&lt;i&gt;正在运行一个步骤：结束后显示其结果；取消（状态栏）会保留已有结果。&lt;/i&gt;</translation>
    </message>
    <message numerus="yes">
        <source>Project open: %n session(s). &lt;b&gt;Next:&lt;/b&gt; 1. Scene Graph.</source>
        <translation>
            <numerusform>项目已打开：%n 个架次。&lt;b&gt;下一步：&lt;/b&gt;1. 场景图。</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>&lt;br&gt;&lt;b&gt;%n session(s) flagged&lt;/b&gt;: read why in the Sessions dock before trusting the map.</source>
        <translation>
            <numerusform>&lt;br&gt;&lt;b&gt;%n 个架次被标记&lt;/b&gt;：请先在架次面板中查看原因，再信任该地图。</numerusform>
        </translation>
    </message>
    <message>
        <source>1. Scene Graph.</source>
        <translation>1. 场景图。</translation>
    </message>
    <message>
        <source>review the loops (Loop review), then 2. RTK Alignment.</source>
        <translation>审查回环（回环审查），然后 2. RTK 对齐。</translation>
    </message>
    <message>
        <source>check the clock offsets (RTK alignment), then 3. Coarse.</source>
        <translation>检查时钟偏移（RTK 对齐），然后 3. 粗优化。</translation>
    </message>
    <message>
        <source>4. Fine: One Step, or Fine: To Convergence.</source>
        <translation>4. 精优化：单步，或 精优化：直至收敛。</translation>
    </message>
    <message>
        <source>check Overlap QA and Checkpoints, then File → Export Map and Trajectories and File → Export Accuracy Report.</source>
        <translation>检查重叠质检和检查点，然后 文件 → 导出地图和轨迹 以及 文件 → 导出精度报告。</translation>
    </message>
    <message>
        <source>another fine step, or Fine: To Convergence.</source>
        <translation>再做一步精优化，或 精优化：直至收敛。</translation>
    </message>
    <message>
        <source>&lt;br&gt;&lt;b&gt;Next:&lt;/b&gt; %1</source>
        <translation>&lt;br&gt;&lt;b&gt;下一步：&lt;/b&gt;%1</translation>
    </message>
</context>
<context>
    <name>umf::ui::OverlapPanel</name>
    <message>
        <source>After the last step</source>
        <translation>上一步之后</translation>
    </message>
    <message>
        <source>Sessions</source>
        <translation>架次</translation>
    </message>
    <message>
        <source>Overlap (m²)</source>
        <translation>重叠面积 (m²)</translation>
    </message>
    <message>
        <source>Plane pairs</source>
        <translation>平面对</translation>
    </message>
    <message>
        <source>Separation mean (m)</source>
        <translation>间距均值 (m)</translation>
    </message>
    <message>
        <source>Separation 95 % (m)</source>
        <translation>间距 95 % (m)</translation>
    </message>
    <message>
        <source>dz mean (m)</source>
        <translation>dz 均值 (m)</translation>
    </message>
    <message>
        <source>|dz| 95 % (m)</source>
        <translation>|dz| 95 % (m)</translation>
    </message>
    <message>
        <source>Flagged</source>
        <translation>标记</translation>
    </message>
    <message>
        <source>Area (m²)</source>
        <translation>面积 (m²)</translation>
    </message>
    <message>
        <source>Centre E, N (m)</source>
        <translation>中心 E, N (m)</translation>
    </message>
    <message>
        <source>Mean dz (m)</source>
        <translation>dz 均值 (m)</translation>
    </message>
    <message>
        <source>Max |dz| (m)</source>
        <translation>最大 |dz| (m)</translation>
    </message>
    <message>
        <source>Select a session pair</source>
        <translation>请选择一对架次</translation>
    </message>
    <message>
        <source>blue: first session lower · white: equal · red: higher (±%1 m)</source>
        <translation>蓝：第一个架次较低 · 白：相等 · 红：较高（±%1 m）</translation>
    </message>
    <message>
        <source>Drape in Viewport</source>
        <translation>叠加到视图</translation>
    </message>
    <message>
        <source>Colour the map by this pair&apos;s height difference</source>
        <translation>按这对架次的高差为地图着色</translation>
    </message>
    <message>
        <source>Export CSV…</source>
        <translation>导出 CSV…</translation>
    </message>
    <message>
        <source>Export Overlap QA</source>
        <translation>导出重叠质检</translation>
    </message>
    <message>
        <source>CSV files (*.csv)</source>
        <translation>CSV 文件 (*.csv)</translation>
    </message>
    <message>
        <source>No overlap QA to export yet</source>
        <translation>尚无可导出的重叠质检</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1：%2</translation>
    </message>
    <message>
        <source>Before the last step</source>
        <translation>上一步之前</translation>
    </message>
    <message>
        <source>Before optimisation (RTK georeference)</source>
        <translation>优化之前（RTK 地理配准）</translation>
    </message>
</context>
<context>
    <name>umf::ui::PipelineController</name>
    <message>
        <source>import</source>
        <translation>导入</translation>
    </message>
    <message>
        <source>scene graph</source>
        <translation>场景图</translation>
    </message>
    <message>
        <source>RTK alignment</source>
        <translation>RTK 对齐</translation>
    </message>
    <message>
        <source>coarse optimisation</source>
        <translation>粗优化</translation>
    </message>
    <message>
        <source>fine optimisation</source>
        <translation>精优化</translation>
    </message>
    <message>
        <source>export</source>
        <translation>导出</translation>
    </message>
    <message>
        <source>Running the %1</source>
        <translation>正在运行%1</translation>
    </message>
    <message>
        <source>Fine iteration %1</source>
        <translation>精优化第 %1 次迭代</translation>
    </message>
    <message>
        <source>fine %1</source>
        <translation>精优化 %1</translation>
    </message>
    <message>
        <source>Reset to the %1</source>
        <translation>重置到%1</translation>
    </message>
    <message>
        <source>reset to %1</source>
        <translation>重置到%1</translation>
    </message>
    <message>
        <source>Recomputing from the %1</source>
        <translation>从%1起重新计算</translation>
    </message>
    <message>
        <source>recompute</source>
        <translation>重新计算</translation>
    </message>
    <message>
        <source>Exporting to %1</source>
        <translation>正在导出到 %1</translation>
    </message>
    <message>
        <source>%1: cannot create the folder</source>
        <translation>%1：无法创建文件夹</translation>
    </message>
    <message numerus="yes">
        <source>Re-verifying %n loop(s) by ICP</source>
        <translation>
            <numerusform>正在用 ICP 重新验证 %n 个回环</numerusform>
        </translation>
    </message>
    <message numerus="yes">
        <source>re-verify %n loop(s)</source>
        <translation>
            <numerusform>重新验证 %n 个回环</numerusform>
        </translation>
    </message>
    <message>
        <source>not evaluated: the map is not georeferenced yet (run the RTK alignment)</source>
        <translation>未评估：地图尚未地理配准（请运行 RTK 对齐）</translation>
    </message>
    <message>
        <source>Checking the map against the checkpoints</source>
        <translation>正在用检查点检核地图</translation>
    </message>
    <message>
        <source>Running the %1 again</source>
        <translation>重新运行%1</translation>
    </message>
</context>
<context>
    <name>umf::ui::PreferencesDialog</name>
    <message>
        <source>Preferences</source>
        <translation>首选项</translation>
    </message>
    <message>
        <source>System language</source>
        <translation>系统语言</translation>
    </message>
    <message>
        <source>Language:</source>
        <translation>语言：</translation>
    </message>
</context>
<context>
    <name>umf::ui::ProjectDocument</name>
    <message>
        <source>Undo: %1</source>
        <translation>撤销：%1</translation>
    </message>
    <message>
        <source>Set %1 to %2</source>
        <translation>将%1设为 %2</translation>
    </message>
    <message>
        <source>Hold session %1 fixed</source>
        <translation>固定架次 %1</translation>
    </message>
    <message>
        <source>Release session %1</source>
        <translation>解除固定架次 %1</translation>
    </message>
    <message>
        <source>Show session %1</source>
        <translation>显示架次 %1</translation>
    </message>
    <message>
        <source>Hide session %1</source>
        <translation>隐藏架次 %1</translation>
    </message>
    <message numerus="yes">
        <source>Add %n session(s)</source>
        <translation>
            <numerusform>添加 %n 个架次</numerusform>
        </translation>
    </message>
    <message>
        <source>Remove session %1</source>
        <translation>移除架次 %1</translation>
    </message>
    <message>
        <source>Change export settings</source>
        <translation>更改导出设置</translation>
    </message>
    <message>
        <source>Colour session %1</source>
        <translation>设置架次 %1 的颜色</translation>
    </message>
    <message>
        <source>Keep the rejected RTK of session %1</source>
        <translation>保留架次 %1 被拒绝的 RTK</translation>
    </message>
    <message>
        <source>Leave out the rejected RTK of session %1</source>
        <translation>不使用架次 %1 被拒绝的 RTK</translation>
    </message>
    <message>
        <source>Remove the checkpoints</source>
        <translation>移除检查点</translation>
    </message>
    <message>
        <source>Use the checkpoints %1</source>
        <translation>使用检查点 %1</translation>
    </message>
</context>
<context>
    <name>umf::ui::RtkPanel</name>
    <message>
        <source>East</source>
        <translation>东</translation>
    </message>
    <message>
        <source>North</source>
        <translation>北</translation>
    </message>
    <message>
        <source>Up</source>
        <translation>天</translation>
    </message>
    <message>
        <source>Session:</source>
        <translation>架次：</translation>
    </message>
    <message>
        <source>Axis:</source>
        <translation>轴：</translation>
    </message>
    <message>
        <source>No RTK alignment: %1</source>
        <translation>无 RTK 对齐：%1</translation>
    </message>
    <message>
        <source>Δt (DTW) = %1 s, refined Δt = %2 s (t_rtk + Δt = t_odometry); GP ℓ = %3 s, σ_f = %4 m, λ = %5; RTK-to-scene RMSE %6 m over %7 pairs%8</source>
        <translation>Δt (DTW) = %1 s，精化 Δt = %2 s（t_rtk + Δt = t_odometry）；GP ℓ = %3 s，σ_f = %4 m，λ = %5；RTK 到场景均方根误差 %6 m（%7 对）%8</translation>
    </message>
    <message>
        <source> (yaw-only fit: straight start-up)</source>
        <translation>（仅偏航拟合：起始段为直线）</translation>
    </message>
    <message>
        <source>Start-up displacement: DTW clock alignment</source>
        <translation>起始段位移：DTW 时钟对齐</translation>
    </message>
    <message>
        <source>odometry time (s)</source>
        <translation>里程计时间 (s)</translation>
    </message>
    <message>
        <source>displacement (m)</source>
        <translation>位移 (m)</translation>
    </message>
    <message>
        <source>RTK, raw time</source>
        <translation>RTK，原始时间</translation>
    </message>
    <message>
        <source>RTK, aligned</source>
        <translation>RTK，已对齐</translation>
    </message>
    <message>
        <source>odometry</source>
        <translation>里程计</translation>
    </message>
    <message>
        <source>MOGP-RTK: mean and ±2σ at every scan time</source>
        <translation>MOGP-RTK：每个扫描时刻的均值和 ±2σ</translation>
    </message>
    <message>
        <source>RTK time since the first scan (s)</source>
        <translation>自第一帧扫描起的 RTK 时间 (s)</translation>
    </message>
    <message>
        <source>%1 (m)</source>
        <translation>%1 (m)</translation>
    </message>
    <message>
        <source>±2σ</source>
        <translation>±2σ</translation>
    </message>
    <message>
        <source>GP mean</source>
        <translation>GP 均值</translation>
    </message>
    <message>
        <source>RTK fixed</source>
        <translation>RTK 固定解</translation>
    </message>
    <message>
        <source>RTK float / single</source>
        <translation>RTK 浮点解 / 单点解</translation>
    </message>
    <message>
        <source>dropout</source>
        <translation>信号中断</translation>
    </message>
</context>
<context>
    <name>umf::ui::SceneGraphPanel</name>
    <message>
        <source>Sessions and their inter-session loops; click an edge to list them</source>
        <translation>架次及其架次间回环；点击边以列出回环</translation>
    </message>
    <message>
        <source>Click an edge of the graph, then a loop.</source>
        <translation>点击图中的一条边，然后选择一个回环。</translation>
    </message>
    <message>
        <source>Submaps before ICP</source>
        <translation>ICP 之前的子地图</translation>
    </message>
    <message>
        <source>Submaps after ICP</source>
        <translation>ICP 之后的子地图</translation>
    </message>
    <message>
        <source>Show the two submaps placed by the descriptor&apos;s transform</source>
        <translation>显示按描述子变换放置的两个子地图</translation>
    </message>
    <message>
        <source>Show the two submaps placed by ICP</source>
        <translation>显示按 ICP 放置的两个子地图</translation>
    </message>
    <message>
        <source>%1 ✓ / %2 ✗</source>
        <translation>%1 ✓ / %2 ✗</translation>
    </message>
    <message>
        <source>%1 loops between %2 and %3</source>
        <translation>%2 与 %3 之间有 %1 个回环</translation>
    </message>
</context>
<context>
    <name>umf::ui::SessionsPanel</name>
    <message>
        <source>Show</source>
        <translation>显示</translation>
    </message>
    <message>
        <source>Fixed</source>
        <translation>固定</translation>
    </message>
    <message>
        <source>Session</source>
        <translation>架次</translation>
    </message>
    <message>
        <source>Id</source>
        <translation>编号</translation>
    </message>
    <message>
        <source>Scans</source>
        <translation>扫描数</translation>
    </message>
    <message>
        <source>Duration (s)</source>
        <translation>时长 (s)</translation>
    </message>
    <message>
        <source>Length (m)</source>
        <translation>航程 (m)</translation>
    </message>
    <message>
        <source>RTK fixed / float / single</source>
        <translation>RTK 固定 / 浮点 / 单点</translation>
    </message>
    <message>
        <source>Clock offset (s)</source>
        <translation>时钟偏移 (s)</translation>
    </message>
    <message>
        <source>RTK residual (m)</source>
        <translation>RTK 残差 (m)</translation>
    </message>
    <message>
        <source>Scene</source>
        <translation>场景</translation>
    </message>
    <message>
        <source>Drift (m)</source>
        <translation>漂移 (m)</translation>
    </message>
    <message>
        <source>Warnings</source>
        <translation>警告</translation>
    </message>
    <message>
        <source>Show the session in the viewport</source>
        <translation>在视图中显示该架次</translation>
    </message>
    <message>
        <source>Hold the session constant in the optimisation (e.g. a surveyed reference flight)</source>
        <translation>在优化中保持该架次不变（例如已测量的参考航线）</translation>
    </message>
    <message>
        <source>How far the optimisation moved the session&apos;s last pose from its RTK-georeferenced odometry</source>
        <translation>优化将该架次最后一个位姿相对于其 RTK 地理配准里程计移动的距离</translation>
    </message>
    <message>
        <source>no RTK</source>
        <translation>无 RTK</translation>
    </message>
    <message>
        <source>—</source>
        <translation>—</translation>
    </message>
    <message>
        <source>Double-click a name to choose the session&apos;s colour</source>
        <translation>双击名称以选择架次的颜色</translation>
    </message>
    <message>
        <source>RTK status</source>
        <translation>RTK 状态</translation>
    </message>
    <message>
        <source>ok, suspect, rtk_rejected (left out of the georeference and the optimisation), rtk_bias_corrected (a constant offset taken off) or rtk_forced; check a rejected session to keep its RTK anyway</source>
        <translation>ok（正常）、suspect（可疑）、rtk_rejected（不参与地理配准和优化）、rtk_bias_corrected（已扣除常量偏移）或 rtk_forced（强制保留）；勾选被拒绝的架次可仍保留其 RTK</translation>
    </message>
    <message>
        <source>clock offset of the RTK stage</source>
        <translation>RTK 阶段的时钟偏移</translation>
    </message>
    <message>
        <source>RTK stage %1 s, corrected by the coarse graph by %2 ms</source>
        <translation>RTK 阶段 %1 s，粗优化图修正 %2 ms</translation>
    </message>
</context>
<context>
    <name>umf::widgets::GraphView</name>
    <message>
        <source>scene %1</source>
        <translation>场景 %1</translation>
    </message>
    <message>
        <source>%1 (root)</source>
        <translation>%1（根）</translation>
    </message>
</context>
</TS>
