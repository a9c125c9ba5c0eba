<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="zh_CN">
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
        <source>Generating the demo scene</source>
        <translation>正在生成演示场景</translation>
    </message>
    <message>
        <source>demo scene</source>
        <translation>演示场景</translation>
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
        <source>&lt;br&gt;session %1</source>
        <translation>&lt;br&gt;架次 %1</translation>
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
    <message>
        <source>A language change takes effect at the next start.</source>
        <translation>语言更改将在下次启动时生效。</translation>
    </message>
</context>
</TS>
